// The whole closed loop of Figure 3.2 in one process: plant source, supervisor and servo nodes
// with the timing of the distributed graph in lockstep, so `hdrive simulate` and a lockstep
// multi-process run compute the same samples (docs/control.md, "Two hops per cycle"):
//   k: measured_k = plant; (setpoint, telemetry_k) = supervisor(measured_k), the set-point for
//      sample k + lead (setpoint_lead(): 1 for vimfc, whose loop closes on the virtual model;
//      0 for ideal, closed on the measurement); command_k = servo(measured_k, the set-point a
//      SetpointRing holding the newest set-points selects for k: the one sent with k-1 under
//      lead 1, none at k = 0); plant holds command_k over [t_k, t_k+1).
// Its configuration, and the node configurations derived from it, are the graph's
// (nodes::SimulationConfig, hdrive/nodes/simulation_config.h).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hdrive/nodes/servo_node.h"
#include "hdrive/nodes/setpoint_ring.h"
#include "hdrive/nodes/sim_node.h"
#include "hdrive/nodes/simulation_config.h"
#include "hdrive/nodes/supervisor_node.h"
#include "hdrive/nodes/tuning_schedule.h"

namespace hdrive::sim {

/// Everything one sample produced, as the graph's topics carry it.
struct SampleRecord {
  signals::MeasuredState measured;
  signals::ServoSetpoint setpoint;  ///< sent with this sample (for sample measured.seq + lead)
  signals::SupervisorTelemetry supervisor;
  signals::ServoTelemetry servo;
  signals::CurrentCommand command;
  signals::PlantTruth truth;
};

class ClosedLoop {
 public:
  /// Validates the configuration and places the plant at the experiment's initial state with
  /// the supervisor enabled and the experiment started (throws std::invalid_argument).
  explicit ClosedLoop(const nodes::SimulationConfig& config);

  /// Runs one sample; returns false once the experiment (or the configured duration) is over.
  bool step(SampleRecord& out);
  /// The parameter changes applied before the sample of the last step() (usually none).
  [[nodiscard]] std::span<const signals::ParameterChange> changes() const { return {changes_.data(), changes_n_}; }

  [[nodiscard]] double period() const { return period_; }
  [[nodiscard]] double duration() const { return duration_; }
  [[nodiscard]] std::uint64_t steps_total() const { return steps_total_; }
  [[nodiscard]] const nodes::SupervisorNode& supervisor() const { return supervisor_; }

 private:
  double period_;
  double duration_;
  std::uint64_t steps_total_;
  nodes::SimNode plant_;
  nodes::SupervisorNode supervisor_;
  nodes::ServoNode servo_;
  nodes::SetpointRing setpoints_;
  nodes::ScheduleCursor<nodes::SupervisorTuning> supervisor_schedule_;
  nodes::ScheduleCursor<nodes::ServoTuning> servo_schedule_;
  std::array<signals::ParameterChange, 2 * tuning::kMaxParams> changes_{};
  std::size_t changes_n_ = 0;
};

}  // namespace hdrive::sim
