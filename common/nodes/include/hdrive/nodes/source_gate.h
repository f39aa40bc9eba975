// SourceGate: whether a plant source (hdrive-sim or hdrive-bridge, in a graph that has both) is
// the active one, from the supervisor's hdrive/plant_selection (docs/bridge.md "Runtime swap").
// A source is active only while the newest selection it received names it AND that selection is
// at most `timeout` old: a source that never heard the supervisor (e.g. just restarted) starts
// inactive, and both go inactive when the supervisor falls silent. An inactive source publishes
// no measured state and applies no current, so two active sources need two supervisors'
// selections at once. Pure logic: time comes from the caller (monotonic seconds).
#pragma once

#include <cstdint>
#include <optional>

#include "hdrive/signals/messages.h"

namespace hdrive::nodes {

class SourceGate {
 public:
  /// `self`: this process's source; `timeout` [s] > 0 (throws std::invalid_argument otherwise).
  SourceGate(signals::PlantSource self, double timeout);

  /// A selection arrived at time `now` [s]. One whose source no IDL enumerator names (a foreign
  /// Fast DDS writer's) is refused: counted, and neither selects nor deselects this source.
  void on_selection(const signals::PlantSelection& selection, double now) noexcept;
  /// Selections refused for an out-of-range enumeration value.
  [[nodiscard]] std::uint64_t refused() const noexcept { return refused_; }
  /// Whether this source may feed the loop at time `now` [s].
  [[nodiscard]] bool active(double now) const noexcept;
  /// The newest selection received, if any.
  [[nodiscard]] const std::optional<signals::PlantSelection>& last() const noexcept { return last_; }

 private:
  signals::PlantSource self_;
  double timeout_;
  std::optional<signals::PlantSelection> last_;
  double received_ = 0.0;
  std::uint64_t refused_ = 0;
};

}  // namespace hdrive::nodes
