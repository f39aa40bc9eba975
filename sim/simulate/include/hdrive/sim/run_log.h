// Writes the graph's topics into a run log (docs/log-format.md) as the logger service does:
// one table per topic, rows from the message field lists (signals/log_rows.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hdrive/log/log_writer.h"
#include "hdrive/sim/closed_loop.h"
#include "hdrive/log/log_rows.h"

namespace hdrive::sim {

/// The six fast-path topic tables, in the order RunLog creates them.
inline constexpr const char* kRunLogTables[] = {"measured_state", "servo_setpoint", "supervisor_telemetry",
                                                "servo_telemetry", "current_command", "plant_truth"};

/// What a run log keeps. The default is the full log. A reduced log (for studies) keeps only the
/// named tables and only the samples whose seq is a multiple of `every`, plus the last sample;
/// each row it keeps is the full log's row for that sample, value for value.
struct RunLogOptions {
  std::vector<std::string> tables;  ///< names from kRunLogTables; empty: all six
  std::uint64_t every = 1;          ///< keep sample k when k % every == 0 (>= 1)
};

class RunLog {
 public:
  /// Creates the chosen topic tables in `writer` (throws std::invalid_argument for an unknown
  /// table name or every = 0).
  explicit RunLog(log::LogWriter& writer, const RunLogOptions& options = {});
  /// Writes the sample if the options keep it.
  void write(const SampleRecord& record);
  /// Writes `last` (the run's last sample) unless write() kept it already.
  void finish(const SampleRecord& last);

 private:
  template <typename T>
  void write_one(const log::TableHandle* table, const T& msg);
  void write_all(const SampleRecord& record);

  log::LogWriter& writer_;
  log::Row row_{};
  std::uint64_t every_;
  bool last_written_ = false;
  bool wrote_any_ = false;
  // A null pointer: the table is not logged.
  log::TableHandle handles_[6]{};
  const log::TableHandle* measured_ = nullptr;
  const log::TableHandle* setpoint_ = nullptr;
  const log::TableHandle* supervisor_ = nullptr;
  const log::TableHandle* servo_ = nullptr;
  const log::TableHandle* command_ = nullptr;
  const log::TableHandle* truth_ = nullptr;
};

}  // namespace hdrive::sim
