#include "hdrive/sim/run_log.h"

namespace hdrive::sim {

RunLog::RunLog(log::LogWriter& writer)
    : writer_(writer),
      measured_(writer.add_table(signals::table_spec<signals::MeasuredState>())),
      setpoint_(writer.add_table(signals::table_spec<signals::ServoSetpoint>())),
      supervisor_(writer.add_table(signals::table_spec<signals::SupervisorTelemetry>())),
      servo_(writer.add_table(signals::table_spec<signals::ServoTelemetry>())),
      command_(writer.add_table(signals::table_spec<signals::CurrentCommand>())),
      truth_(writer.add_table(signals::table_spec<signals::PlantTruth>())) {}

template <typename T>
void RunLog::write_one(log::TableHandle table, const T& msg) {
  writer_.append(table, signals::to_row(msg, row_));
}

void RunLog::write(const SampleRecord& r) {
  write_one(measured_, r.measured);
  write_one(setpoint_, r.setpoint);
  write_one(supervisor_, r.supervisor);
  write_one(servo_, r.servo);
  write_one(command_, r.command);
  write_one(truth_, r.truth);
}

}  // namespace hdrive::sim
