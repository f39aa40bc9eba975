#include "hdrive/nodes/setpoint_ring.h"

namespace hdrive::nodes {

void SetpointRing::push(const signals::ServoSetpoint& s) {
  slots_[next_] = s;
  next_ = (next_ + 1) % kSize;
  if (count_ < kSize) ++count_;
}

const signals::ServoSetpoint* SetpointRing::select(std::uint64_t k) const {
  if (count_ == 0) return nullptr;
  const signals::ServoSetpoint* best = nullptr;
  // Oldest to newest, so a later arrival wins a tie.
  for (std::size_t i = 0; i < count_; ++i) {
    const signals::ServoSetpoint& s = slots_[(next_ + kSize - count_ + i) % kSize];
    if (s.measured_seq <= k && (best == nullptr || s.measured_seq >= best->measured_seq)) best = &s;
  }
  return best != nullptr ? best : &slots_[(next_ + kSize - 1) % kSize];
}

bool SetpointRing::covers(std::uint64_t k) const {
  for (std::size_t i = 0; i < count_; ++i) {
    if (slots_[i].measured_seq >= k) return true;
  }
  return false;
}

}  // namespace hdrive::nodes
