// swap_inject: the test's hand on the running graph (tests/swap). It publishes what no service
// would, as a writer other than the servo (so the bridge's command gate refuses it):
//   swap_inject DOMAIN late|nan|over    one CurrentCommand answering the newest bridge sample:
//                                       late: measured_seq 100 samples old; nan: i_x = NaN;
//                                       over: i_x = 100 A (beyond any trip_current)
//   swap_inject DOMAIN flood            0.3 s of commands at 2 kHz answering the newest bridge
//                                       sample (enable, 5 A): trips the foreign_writer interlock
//   swap_inject DOMAIN param NAME VALUE a ParameterUpdate to target "bridge" (emulated fault inputs)
// Exit 0 when published, 1 when no bridge sample was seen, 2 for bad usage.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <thread>

#include "hdrive/service/endpoints.h"
#include "hdrive/transport/participant.h"

using namespace std::chrono;

/// Waits until `writer` has a matched reader and its reader count has not changed for 300 ms:
/// the topics have several readers (the bridge and the logger, ...), durability is volatile, and
/// publishing at the first match loses the sample for the readers not matched yet.
template <typename Writer>
void wait_for_readers(const Writer& writer) {
  const auto deadline = steady_clock::now() + seconds(5);
  auto readers = writer.status().matched_readers;
  auto stable_since = steady_clock::now();
  while (steady_clock::now() < deadline && (readers < 1 || steady_clock::now() - stable_since < milliseconds(300))) {
    std::this_thread::sleep_for(milliseconds(10));
    const auto now = writer.status().matched_readers;
    if (now != readers) {
      readers = now;
      stable_since = steady_clock::now();
    }
  }
}

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: swap_inject DOMAIN late|nan|over|flood | swap_inject DOMAIN param NAME VALUE\n");
    return 2;
  }
  hdrive::transport::TransportConfig tc;
  tc.domain = static_cast<std::uint32_t>(std::atoi(argv[1]));
  tc.shm = hdrive::transport::ShmMode::off;
  hdrive::transport::Participant participant(tc);
  const std::string what = argv[2];
  if (what == "param") {
    if (argc != 5) return 2;
    hdrive::service::Publisher<hdrive::signals::ParameterUpdate> pub(participant);
    wait_for_readers(pub.writer());
    hdrive::signals::ParameterUpdate u;
    u.update_id = 1;
    u.target.assign("bridge");
    u.name.assign(argv[3]);
    u.value = std::atof(argv[4]);
    const bool ok = pub.publish(u);
    std::this_thread::sleep_for(milliseconds(200));  // reliable delivery before the participant goes
    return ok ? 0 : 1;
  }
  if (what != "late" && what != "nan" && what != "over" && what != "flood") return 2;
  hdrive::service::Subscriber<hdrive::signals::MeasuredState> measured(participant);
  hdrive::service::Publisher<hdrive::signals::CurrentCommand> commands(participant);
  wait_for_readers(commands.writer());
  hdrive::signals::MeasuredState m;
  bool seen = false;
  const auto deadline = steady_clock::now() + seconds(5);
  while (steady_clock::now() < deadline) {
    (void)measured.wait(milliseconds(50));
    hdrive::signals::MeasuredState s;
    if (measured.take_latest(s) && s.source == hdrive::signals::PlantSource::hardware) {
      m = s;
      seen = true;
      if (m.seq > 200) break;
    }
  }
  if (!seen) return 1;
  hdrive::signals::CurrentCommand c;
  c.seq = 1;
  c.t = m.t;
  c.measured_seq = what == "late" ? m.seq - 100 : m.seq;
  c.enable = true;
  if (what == "nan") c.i_x = std::numeric_limits<double>::quiet_NaN();
  if (what == "over") c.i_x = 100.0;
  bool ok = true;
  if (what == "flood") {
    c.i_x = c.i_y1 = c.i_y2 = 5.0;
    const auto end = steady_clock::now() + milliseconds(300);
    while (steady_clock::now() < end) {
      hdrive::signals::MeasuredState s;
      if (measured.take_latest(s) && s.source == hdrive::signals::PlantSource::hardware) {
        c.measured_seq = s.seq;
        c.t = s.t;
      }
      ok = commands.publish(c) && ok;
      ++c.seq;
      std::this_thread::sleep_for(microseconds(500));
    }
  } else {
    ok = commands.publish(c);
  }
  std::this_thread::sleep_for(milliseconds(200));
  return ok ? 0 : 1;
}
