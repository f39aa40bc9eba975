#pragma once
// PingSample <-> hdrive_msg_MeasuredState, the one fixed-size type every latency program sends
// (raw iceoryx uses it as its payload too, so both carry the same bytes). Fields reused:
// seq = seq, t = t_sent, x = t_echo_recv, flags bit 31 = is_pong; the rest stays zero.

#include <cstdint>

#include "hdrive.h"  // generated C structs (target hdrive_msg_cyclone)
#include "pingpong.h"

namespace hdrive::bench {

inline constexpr std::uint32_t kPongFlag = 1U << 31;

inline void to_message(const PingSample& s, hdrive_msg_MeasuredState& m) noexcept {
  m.seq = s.seq;
  m.t = s.t_sent;
  m.x = s.t_echo_recv;
  m.flags = s.is_pong ? kPongFlag : 0U;
}

inline PingSample from_message(const hdrive_msg_MeasuredState& m) noexcept {
  return PingSample{m.seq, m.t, m.x, (m.flags & kPongFlag) != 0};
}

}  // namespace hdrive::bench
