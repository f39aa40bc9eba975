// Writes the graph's topics into a run log (docs/log-format.md) as the logger service does:
// one table per topic, rows from the message field lists (signals/log_rows.h).
#pragma once

#include "hdrive/log/log_writer.h"
#include "hdrive/sim/closed_loop.h"
#include "hdrive/signals/log_rows.h"

namespace hdrive::sim {

class RunLog {
 public:
  /// Creates the six fast-path topic tables in `writer`.
  explicit RunLog(log::LogWriter& writer);
  void write(const SampleRecord& record);

 private:
  template <typename T>
  void write_one(log::TableHandle table, const T& msg);

  log::LogWriter& writer_;
  signals::Row row_{};
  log::TableHandle measured_, setpoint_, supervisor_, servo_, command_, truth_;
};

}  // namespace hdrive::sim
