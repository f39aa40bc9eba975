#pragma once
// The ping-pong protocol shared by the latency programs (raw iceoryx, hdrive transport), so
// every transport is measured by the same loop and summarized the same way.
//
// Both ends run on one host, so CLOCK_MONOTONIC stamps are comparable between processes:
//   ping: stamps t_sent, sends seq;  pong: stamps t_echo_recv on arrival, sends the sample back;
//   ping: on arrival, half round trip = (now - t_sent) / 2, one-way = t_echo_recv - t_sent.
// A ping whose pong does not come back within kPongTimeout is counted lost; the next ping goes
// out with the next seq and stale pongs are skipped; after kMaxConsecutiveLost losses in a row
// the link counts as stalled and the run ends early. seq kStopSeq tells the pong to exit.
//
// A Link is a transport end with:
//   bool send(const PingSample&);                      (false: could not send)
//   bool wait(std::chrono::nanoseconds timeout);       (true: data may be available)
//   bool take(PingSample& out);                        (false: nothing left to take)
// All times are seconds on CLOCK_MONOTONIC; printed statistics are microseconds.

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

namespace hdrive::bench {

struct PingSample {
  std::uint64_t seq = 0;
  double t_sent = 0.0;       ///< [s] CLOCK_MONOTONIC when ping sent it
  double t_echo_recv = 0.0;  ///< [s] CLOCK_MONOTONIC when pong received it (0 on the ping leg)
  bool is_pong = false;      ///< direction marker: pongs never count as pings and vice versa
};

inline constexpr std::uint64_t kStopSeq = std::numeric_limits<std::uint64_t>::max();
inline constexpr std::chrono::milliseconds kPongTimeout{1000};
inline constexpr std::size_t kMaxConsecutiveLost = 3;

/// [s] CLOCK_MONOTONIC.
inline double monotonic_now() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Percentiles by nearest rank of a copy of `us` [us].
struct Summary {
  std::size_t n = 0;
  double p50 = 0, p99 = 0, p999 = 0, max = 0, mean = 0, min = 0;
};

inline Summary summarize(std::vector<double> us) {
  Summary s;
  s.n = us.size();
  if (us.empty()) return s;
  std::sort(us.begin(), us.end());
  const auto rank = [&](double q) {
    const auto i = static_cast<std::size_t>(q * static_cast<double>(us.size() - 1) + 0.5);
    return us[std::min(i, us.size() - 1)];
  };
  s.p50 = rank(0.5);
  s.p99 = rank(0.99);
  s.p999 = rank(0.999);
  s.min = us.front();
  s.max = us.back();
  double sum = 0;
  for (double v : us) sum += v;
  s.mean = sum / static_cast<double>(us.size());
  return s;
}

inline std::string to_json(const Summary& s) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "{\"n\": %zu, \"min\": %.3f, \"p50\": %.3f, \"p99\": %.3f, \"p999\": %.3f, \"max\": %.3f, \"mean\": %.3f}",
                s.n, s.min, s.p50, s.p99, s.p999, s.max, s.mean);
  return buf;
}

struct PingResult {
  std::vector<double> half_rtt_us;
  std::vector<double> oneway_us;
  std::size_t lost = 0;
  bool handshake = false;
  bool stalled = false;  ///< ended early: kMaxConsecutiveLost pongs in a row did not come back
};

/// Sends one ping, waits for its pong; appends to `r` when `record`. Returns false if lost.
template <class Link>
bool ping_once(Link& link, std::uint64_t seq, PingResult& r, bool record) {
  PingSample out{seq, monotonic_now(), 0.0, false};
  if (!link.send(out)) return false;
  const double deadline = out.t_sent + std::chrono::duration<double>(kPongTimeout).count();
  PingSample in;
  while (monotonic_now() < deadline) {
    if (!link.wait(kPongTimeout)) continue;
    while (link.take(in)) {
      if (!in.is_pong || in.seq != seq) continue;  // stale pong of a lost ping
      const double now = monotonic_now();
      if (record) {
        r.half_rtt_us.push_back(0.5e6 * (now - in.t_sent));
        r.oneway_us.push_back(1e6 * (in.t_echo_recv - in.t_sent));
      }
      return true;
    }
  }
  return false;
}

/// The ping side: a handshake (pings until one returns, at most `connect_timeout`), `warmup`
/// unrecorded round trips, `count` recorded ones, then a stop message.
template <class Link>
PingResult run_ping(Link& link, std::size_t count, std::size_t warmup, std::chrono::seconds connect_timeout) {
  PingResult r;
  r.half_rtt_us.reserve(count);
  r.oneway_us.reserve(count);
  std::uint64_t seq = 1;
  const double give_up = monotonic_now() + static_cast<double>(connect_timeout.count());
  while (!r.handshake && monotonic_now() < give_up) r.handshake = ping_once(link, seq++, r, false);
  if (!r.handshake) return r;
  for (std::size_t i = 0; i < warmup; ++i) ping_once(link, seq++, r, false);
  std::size_t lost_in_a_row = 0;
  for (std::size_t i = 0; i < count && !r.stalled; ++i) {
    const bool ok = ping_once(link, seq++, r, true);
    r.lost += ok ? 0 : 1;
    lost_in_a_row = ok ? 0 : lost_in_a_row + 1;
    r.stalled = lost_in_a_row >= kMaxConsecutiveLost;
  }
  for (int i = 0; i < 3; ++i) link.send(PingSample{kStopSeq, monotonic_now(), 0.0, false});
  return r;
}

/// The pong side: echoes pings until the stop message or `idle_timeout` without a ping.
/// Returns the number of pings echoed.
template <class Link>
std::size_t run_pong(Link& link, std::chrono::seconds idle_timeout) {
  std::size_t echoed = 0;
  double last = monotonic_now();
  PingSample in;
  for (;;) {
    if (link.wait(std::chrono::milliseconds(200))) {
      while (link.take(in)) {
        if (in.is_pong) continue;
        if (in.seq == kStopSeq) return echoed;
        in.t_echo_recv = monotonic_now();
        in.is_pong = true;
        if (link.send(in)) ++echoed;
        last = in.t_echo_recv;
      }
    }
    if (monotonic_now() - last > static_cast<double>(idle_timeout.count())) return echoed;
  }
}

/// The JSON line a ping program prints on stdout (parsed by scripts/bench).
inline void print_ping_json(const char* transport, const PingResult& r, const std::string& extra) {
  std::printf("{\"transport\": \"%s\", \"handshake\": %s, \"stalled\": %s, \"lost\": %zu, \"half_rtt_us\": %s, \"oneway_us\": %s%s%s}\n",
              transport, r.handshake ? "true" : "false", r.stalled ? "true" : "false", r.lost, to_json(summarize(r.half_rtt_us)).c_str(),
              to_json(summarize(r.oneway_us)).c_str(), extra.empty() ? "" : ", ", extra.c_str());
  std::fflush(stdout);
}

}  // namespace hdrive::bench
