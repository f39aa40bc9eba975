// The servo's choice of set-point for a measured sample (hdrive-servo and `hdrive simulate`).
//
// The supervisor sends the set-point for sample k+1 with sample k under virtual_model feedback
// (setpoint_lead() = 1, docs/control.md "Two hops per cycle"), so a set-point for a later
// sample can arrive before the servo has answered the current one. The ring keeps the newest
// kSize arrivals (fixed storage, no allocation) and select(k) returns, for sample k, the one with
// the largest measured_seq <= k, the later arrival on a tie (a supervisor's disable after a
// missing sample, or a restarted supervisor, replaces what was sent for that sample). When none
// is <= k (the first sample under lead 1, or a set-point claiming a future sample) it returns the
// newest arrival: the servo takes its enable and, its measured_seq being ahead, holds.
// Set-points from an earlier plant source (higher seq after a swap) leave after kSize arrivals.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "hdrive/control/high_level_controller.h"
#include "hdrive/signals/messages.h"

namespace hdrive::nodes {

class SetpointRing {
 public:
  static constexpr std::size_t kSize = 4;

  void push(const signals::ServoSetpoint& s);
  /// The set-point for sample k (see the header comment); nullptr before the first push.
  [[nodiscard]] const signals::ServoSetpoint* select(std::uint64_t k) const;
  /// True once a set-point for sample k or a later one has arrived: from then on select(k) is
  /// final (the supervisor sends them in sample order), so a servo that must use exactly the
  /// set-point of its sample (lockstep, lead 0) waits for this.
  [[nodiscard]] bool covers(std::uint64_t k) const;
  [[nodiscard]] bool empty() const { return count_ == 0; }

 private:
  std::array<signals::ServoSetpoint, kSize> slots_{};
  std::size_t next_ = 0;   // slot the next arrival goes to
  std::size_t count_ = 0;  // filled slots
};

/// How long [s] the servo waits for a set-point covering its sample once it has the sample:
/// lockstep: up to `lockstep_timeout` (the set-point of its sample, as `hdrive simulate` uses it);
/// real time: half a period with `lead` 0 (same-sample set-points: measured feedback, the chained
/// form); a quarter period with lead 1 (the virtual model), where the set-point was sent with the sample before and is
/// normally there already: a supervisor delayed past the sample (on the same CPU below the
/// servo's priority, or across the network) still delivers, instead of the servo answering with
/// the set-point one period old, a step of v T in the reference that kicks the servo loops. The
/// answer still leaves within the period; without a supervisor it is a quarter period later.
[[nodiscard]] constexpr double setpoint_wait(bool lockstep, std::uint64_t lead, double period,
                                             double lockstep_timeout) {
  if (lockstep) return lockstep_timeout;
  return lead == 0 ? 0.5 * period : 0.25 * period;
}

}  // namespace hdrive::nodes
