// Scheduled parameter changes ("at sample k", issue 13): prepared before the run (validated in
// order against the values the earlier ones leave, filters designed), then applied by the loop
// before the measured sample they name, in `hdrive simulate` (sim::ClosedLoop) and in a lockstep
// graph's services alike, so both compute the same samples. Also the change rows of the log.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "hdrive/nodes/servo_node.h"
#include "hdrive/nodes/supervisor_node.h"
#include "hdrive/tuning/params.h"

namespace hdrive::nodes {

/// The `who` of a scheduled change in the log: the same in `hdrive simulate` and a graph, so both
/// logs' parameter_change tables are identical.
inline constexpr const char* kScheduleWho = "schedule";

template <class Tuning>
struct ScheduledTuning {
  std::uint64_t sample = 0;
  Tuning tuning{};
};

/// The servo's part of `schedule`, prepared for a servo with `config` on a plant source whose
/// amplifiers stop at `hardware_current_limit` [A]. Throws std::invalid_argument with the
/// refusal (tuning::Verdict::message()) of the first request refused.
[[nodiscard]] std::vector<ScheduledTuning<ServoTuning>> prepare_servo_schedule(
    const ServoNodeConfig& config, double hardware_current_limit, std::span<const tuning::ScheduledRequest> schedule);
/// The supervisor's part against `params` (the node's param_table(): a controller plugin's
/// tunables included) from its initial values, validated as for a running experiment (a lockstep
/// graph and `hdrive simulate` start theirs at sample 0): idle-only parameters are refused.
[[nodiscard]] std::vector<ScheduledTuning<SupervisorTuning>> prepare_supervisor_schedule(
    const SupervisorParams& params, double sample_period, std::span<const tuning::ScheduledRequest> schedule);

/// Applies the scheduled entries due before sample `seq` (at time t) to `node`, in order; calls
/// `on_applied(const tuning::Applied&)` for each. No allocation.
template <class Tuning>
class ScheduleCursor {
 public:
  explicit ScheduleCursor(std::vector<ScheduledTuning<Tuning>> entries) : entries_(std::move(entries)) {}
  template <class Node, class F>
  void apply_due(Node& node, std::uint64_t seq, double t, F&& on_applied) {
    while (next_ < entries_.size() && entries_[next_].sample <= seq) {
      on_applied(node.apply(entries_[next_].tuning, seq, t));
      ++next_;
    }
  }

 private:
  std::vector<ScheduledTuning<Tuning>> entries_;
  std::size_t next_ = 0;
};

/// One hdrive/parameter_change message per parameter `applied` changed (none when refused), in
/// table order, into `out`; returns how many. No allocation.
std::size_t change_messages(const tuning::ServiceTable& table, const tuning::Applied& applied, std::string_view who,
                            std::array<signals::ParameterChange, tuning::kMaxParams>& out) noexcept;

}  // namespace hdrive::nodes
