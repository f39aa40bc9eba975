#include "hdrive/sim/run_log.h"

#include <algorithm>
#include <stdexcept>

namespace hdrive::sim {

RunLog::RunLog(log::LogWriter& writer, const RunLogOptions& options) : writer_(writer), every_(options.every) {
  if (every_ < 1) throw std::invalid_argument("run log: every must be >= 1");
  for (const std::string& name : options.tables) {
    if (std::find_if(std::begin(kRunLogTables), std::end(kRunLogTables),
                     [&](const char* t) { return name == t; }) == std::end(kRunLogTables)) {
      std::string known;
      for (const char* t : kRunLogTables) known += (known.empty() ? "" : ", ") + std::string(t);
      throw std::invalid_argument("run log: unknown table '" + name + "' (known: " + known + ")");
    }
  }
  const auto wanted = [&](const char* name) {
    return options.tables.empty() || std::find(options.tables.begin(), options.tables.end(), name) != options.tables.end();
  };
  // Tables are created in kRunLogTables order whatever order the options name them in.
  const auto add = [&](std::size_t i, const log::TableSpec& spec) -> const log::TableHandle* {
    if (!wanted(kRunLogTables[i])) return nullptr;
    handles_[i] = writer.add_table(spec);
    return &handles_[i];
  };
  measured_ = add(0, log::table_spec<signals::MeasuredState>());
  setpoint_ = add(1, log::table_spec<signals::ServoSetpoint>());
  supervisor_ = add(2, log::table_spec<signals::SupervisorTelemetry>());
  servo_ = add(3, log::table_spec<signals::ServoTelemetry>());
  command_ = add(4, log::table_spec<signals::CurrentCommand>());
  truth_ = add(5, log::table_spec<signals::PlantTruth>());
}

template <typename T>
void RunLog::write_one(const log::TableHandle* table, const T& msg) {
  if (table != nullptr) writer_.append(*table, log::to_row(msg, row_));
}

void RunLog::write_all(const SampleRecord& r) {
  write_one(measured_, r.measured);
  write_one(setpoint_, r.setpoint);
  write_one(supervisor_, r.supervisor);
  write_one(servo_, r.servo);
  write_one(command_, r.command);
  write_one(truth_, r.truth);
}

void RunLog::write(const SampleRecord& r) {
  wrote_any_ = true;
  last_written_ = r.measured.seq % every_ == 0;
  if (last_written_) write_all(r);
}

void RunLog::finish(const SampleRecord& last) {
  if (wrote_any_ && !last_written_) write_all(last);
  last_written_ = true;
}

}  // namespace hdrive::sim
