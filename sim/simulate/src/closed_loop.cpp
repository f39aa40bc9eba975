#include "hdrive/sim/closed_loop.h"

#include <cmath>
#include <stdexcept>

#include "hdrive/control/experiments.h"

namespace hdrive::sim {

namespace {

Experiment find_experiment(const nodes::SimulationConfig& c) {
  auto e = experiment_by_name(c.experiment, 1.0 / c.rate);
  if (!e) throw std::invalid_argument("unknown experiment '" + c.experiment + "' (known: " + kExperimentNames + ")");
  return *e;
}

}  // namespace

ClosedLoop::ClosedLoop(const nodes::SimulationConfig& c)
    : period_(1.0 / c.rate),
      duration_(c.duration > 0.0 ? c.duration : find_experiment(c).duration),
      steps_total_(static_cast<std::uint64_t>(std::llround(duration_ * c.rate))),
      plant_(nodes::make_plant(c), nodes::sim_node_config(c)),
      supervisor_(nodes::supervisor_node_config(c)),
      servo_(nodes::servo_node_config(c)),
      supervisor_schedule_(
          nodes::prepare_supervisor_schedule(supervisor_.param_table(), period_, nodes::scheduled_requests(c))),
      servo_schedule_(nodes::prepare_servo_schedule(nodes::servo_node_config(c), nodes::sim_node_config(c).current_limit,
                                                    nodes::scheduled_requests(c))) {
  const Experiment e = find_experiment(c);
  plant_.reset(link_state_of(c.initial_state.value_or(e.x0)));
  for (const auto& cmd : {nodes::operator_command(signals::CommandKind::enable),
                          nodes::operator_command(signals::CommandKind::start, c.experiment)}) {
    const auto ack = supervisor_.handle(cmd);
    if (!ack.accepted) throw std::invalid_argument(std::string(ack.reason.view()));
  }
}

bool ClosedLoop::step(SampleRecord& out) {
  if (plant_.seq() >= steps_total_) return false;
  out.measured = plant_.measure();
  // Scheduled changes at the cycle boundary before this sample, as the graph's services apply them.
  changes_n_ = 0;
  auto record = [&](const tuning::ServiceTable& table) {
    return [&](const tuning::Applied& a) {
      std::array<signals::ParameterChange, tuning::kMaxParams> rows;
      const std::size_t n = nodes::change_messages(table, a, nodes::kScheduleWho, rows);
      for (std::size_t i = 0; i < n && changes_n_ < changes_.size(); ++i) changes_[changes_n_++] = rows[i];
    };
  };
  supervisor_schedule_.apply_due(supervisor_, out.measured.seq, out.measured.t, record(supervisor_.param_table().table()));
  servo_schedule_.apply_due(servo_, out.measured.seq, out.measured.t, record(tuning::servo_table()));
  const auto sup = supervisor_.on_sample(out.measured);
  out.setpoint = sup.setpoint;
  out.supervisor = sup.telemetry;
  setpoints_.push(sup.setpoint);
  const auto servo = servo_.on_sample(out.measured, setpoints_.select(out.measured.seq));
  out.servo = servo.telemetry;
  out.command = servo.command;
  plant_.apply(out.command);
  out.truth = plant_.truth();
  plant_.advance();
  return true;
}

}  // namespace hdrive::sim
