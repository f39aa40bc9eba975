// The current amplifiers and the computation delay between a measurement and its command.
//   delay:  the command computed from sample k is applied over [t_{k+d}, t_{k+d+1}), d samples
//           (the rig's controller computes within a sample and its output is latched at the next
//           sample instant: d = 1; the nominal lockstep loop applies it at once, d = 0).
//   limit:  i_ref = clamp(i_cmd, -I_max, I_max)           (the amplifier's own saturation)
//   lag:    i' = 2 pi f_a (i_ref - i)                     (current loop bandwidth f_a)
// The lag is integrated exactly under the held reference: i+ = i + (1 - e^{-2 pi f_a h})(i_ref - i).
// Zero limit or bandwidth: that part is ideal. Fixed-size state, no allocation.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "hdrive/model/types.h"

namespace hdrive::twin {

struct AmplifierParams {
  double current_limit = 0.0;  ///< I_max [A]; 0: none
  double bandwidth = 0.0;      ///< f_a [Hz]; 0: ideal (i = i_ref)
  int delay_samples = 0;       ///< d, 0..kMaxDelay

  static constexpr int kMaxDelay = 4;
  [[nodiscard]] bool active() const { return current_limit > 0.0 || bandwidth > 0.0 || delay_samples > 0; }
};

/// The last d commands; push() returns the one d samples old (zero until d commands have come).
class CommandDelay {
 public:
  explicit CommandDelay(int samples = 0) : d_(samples) {}
  void reset() { ring_ = {}; }
  MachineCurrents push(const MachineCurrents& u) {
    if (d_ == 0) return u;
    const MachineCurrents out = ring_[static_cast<std::size_t>(head_)];
    ring_[static_cast<std::size_t>(head_)] = u;
    head_ = (head_ + 1) % d_;
    return out;
  }

 private:
  int d_;
  int head_ = 0;
  std::array<MachineCurrents, AmplifierParams::kMaxDelay> ring_{};
};

class Amplifier {
 public:
  explicit Amplifier(const AmplifierParams& p = {}) : p_(p) {}
  /// The lag's factor for sub-steps of h [s].
  void set_step(double h) { alpha_ = p_.bandwidth > 0.0 ? 1.0 - std::exp(-2.0 * std::numbers::pi * p_.bandwidth * h) : 1.0; }
  void reset() { i_ = {}; }
  /// One sub-step with the reference held: returns the current the motor gets over it [A].
  const MachineCurrents& step(const MachineCurrents& command) {
    i_.i_x += alpha_ * (limited(command.i_x) - i_.i_x);
    i_.i_y1 += alpha_ * (limited(command.i_y1) - i_.i_y1);
    i_.i_y2 += alpha_ * (limited(command.i_y2) - i_.i_y2);
    return i_;
  }
  [[nodiscard]] const MachineCurrents& current() const { return i_; }

 private:
  [[nodiscard]] double limited(double i) const {
    return p_.current_limit > 0.0 ? std::clamp(i, -p_.current_limit, p_.current_limit) : i;
  }
  AmplifierParams p_;
  double alpha_ = 1.0;
  MachineCurrents i_{};
};

}  // namespace hdrive::twin
