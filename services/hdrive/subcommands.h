// The `hdrive` tool's subcommands; each takes argv from its own name on and returns the exit
// code (0 ok, 1 failure, 2 usage error).
#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "hdrive/twin/welch.h"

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
/// `hdrive dashboard` (dashboard.cpp).
int dashboard(int argc, const char* const* argv);
/// `hdrive log play` (log_play.cpp).
int play(int argc, const char* const* argv);
int param(int argc, const char* const* argv);
int events(int argc, const char* const* argv);
int topics(int argc, const char* const* argv);
/// `hdrive config-keys` (config_keys_tool.cpp).
int config_keys(int argc, const char* const* argv);

/// "hdrive" and argv joined by spaces, for _meta command_line (simulate.cpp).
[[nodiscard]] std::string command_line(int argc, const char* const* argv);
/// "a,b,,c" -> {a, b, c} (simulate.cpp).
[[nodiscard]] std::vector<std::string> split_list(const std::string& list);
/// write(std::cout) for an empty path, else write into the file at path (throws if it cannot).
void write_output(const std::string& path, const std::function<void(std::ostream&)>& write);

/// The amplifier limit [A] the run's servo applied, from the log's meta (log_tool.cpp).
[[nodiscard]] double logged_current_limit(const log::LogReader& reader);

/// The residual-motion spectrum of a run (log_spectrum.cpp): which table and columns, from when
/// (from < 0: half-way through the logged time).
struct SpectrumRequest {
  std::string topic;
  std::vector<std::string> columns;
  double from = 2.0;  ///< [s], as hdrive log quality's transient
};
struct SpectrumMark {
  std::string label;
  double frequency;  ///< [Hz]
};
struct LogSpectrum {
  std::string topic;
  double from = 0.0, fs = 0.0;
  std::size_t samples = 0;
  std::vector<std::string> columns;
  std::vector<twin::Spectrum> spectra;  ///< one per column
  std::vector<SpectrumMark> marks;      ///< chained form 1/eps and harmonics, twin modes
};
/// Chained run: measured_state x, y1, theta from half-way; else the servo errors from 2 s.
[[nodiscard]] SpectrumRequest default_spectrum_request(const log::LogReader& reader);
/// Throws for a missing table or column, too few rows (std::invalid_argument), non-finite values.
[[nodiscard]] LogSpectrum log_spectrum(const log::LogReader& reader, const SpectrumRequest& request);
/// '# welch: ...' and '# mark,LABEL,HZ' lines, a header 'f,COLUMN...', one row per bin.
void write_spectrum_csv(const LogSpectrum& s, std::ostream& out);
int log_spectrum_command(int argc, const char* const* argv);

}  // namespace hdrive::tool
