// One closed-loop run written to its run log: what `hdrive simulate` does for one run and
// `hdrive study` for each of its runs.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "hdrive/sim/closed_loop.h"
#include "hdrive/sim/run_log.h"

namespace hdrive::sim {

/// Rows per multi-row INSERT in a simulation's log (log::WriterOptions::batch_rows).
inline constexpr std::size_t kSimulationBatchRows = 64;

struct LoggedRunOptions {
  RunLogOptions log{};
  std::vector<std::pair<std::string, std::string>> meta;  ///< _meta rows written before the samples
  bool overwrite = false;   ///< replace an existing file
  bool progress = false;    ///< a line on stderr every 2 s of wall time
  bool record_fault = false;  ///< _meta supervisor_fault: the fault reason at the end ("" for none)
  /// The numeric tables' pages written by LogWriter itself (log::WriterOptions::direct_pages);
  /// false: every row through SQLite's INSERT, as before (the same file contents; benchmarks).
  bool direct_pages = true;
};

struct LoggedRun {
  double simulated = 0.0;   ///< [s]
  double wall = 0.0;        ///< [s] the loop and the log's close
  bool fault = false;       ///< the supervisor ended in fault
  std::string fault_reason;
};

/// Runs config's closed loop to its end, writing every sample the options keep into the log at
/// path (throws what ClosedLoop and LogWriter throw).
LoggedRun run_logged(const nodes::SimulationConfig& config, const std::string& path,
                     const LoggedRunOptions& options = {});

}  // namespace hdrive::sim
