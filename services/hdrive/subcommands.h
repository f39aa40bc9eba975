// The `hdrive` tool's subcommands; each takes argv from its own name on and returns the exit
// code (0 ok, 1 failure, 2 usage error).
#pragma once

namespace hdrive::log {
class LogReader;
}

namespace hdrive::tool {

int simulate(int argc, const char* const* argv);
int analyze(int argc, const char* const* argv);
int log(int argc, const char* const* argv);
int launch(int argc, const char* const* argv);
int status(int argc, const char* const* argv);
int echo(int argc, const char* const* argv);
int cmd(int argc, const char* const* argv);
int demo(int argc, const char* const* argv);
int security(int argc, const char* const* argv);

/// The amplifier limit [A] the run's servo applied, from the log's meta (log_tool.cpp).
[[nodiscard]] double logged_current_limit(const log::LogReader& reader);

}  // namespace hdrive::tool
