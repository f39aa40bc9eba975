// The `hdrive` tool's subcommands; each takes argv from its own name on and returns the exit
// code (0 ok, 1 failure, 2 usage error).
#pragma once

#include <string>
#include <vector>

namespace hdrive::log {
class LogReader;
}

namespace hdrive::tool {

int simulate(int argc, const char* const* argv);
int study(int argc, const char* const* argv);
int analyze(int argc, const char* const* argv);
int log(int argc, const char* const* argv);
int launch(int argc, const char* const* argv);
int status(int argc, const char* const* argv);
int echo(int argc, const char* const* argv);
int cmd(int argc, const char* const* argv);
int demo(int argc, const char* const* argv);
int security(int argc, const char* const* argv);

/// "hdrive" and argv joined by spaces, for _meta command_line (simulate.cpp).
[[nodiscard]] std::string command_line(int argc, const char* const* argv);
/// "a,b,,c" -> {a, b, c} (simulate.cpp).
[[nodiscard]] std::vector<std::string> split_list(const std::string& list);
/// The amplifier limit [A] the run's servo applied, from the log's meta (log_tool.cpp).
[[nodiscard]] double logged_current_limit(const log::LogReader& reader);

}  // namespace hdrive::tool
