// hdrive-transport-probe: a publisher or subscriber of one hdrive topic, driven by flags, for
// the transport tests (tests/transport/*.sh). Prints key=value lines on stdout.
//
//   probe --role pub --topic measured_state --count 300 --rate 100 --tag 7 [transport flags]
//   probe --role sub --topic measured_state --count 300 --tag 7 --timeout 20 --require-shm
//   probe --role pub --topic status --count 0 --rate 20             (until killed)
//   probe --role pub --topic status --silent-after 20 --linger 10   (goes silent, stays alive)
//   probe --role sub --topic status --wait-event liveliness|deadline --timeout 15
//   probe --role check-roudi                         (exit 0 RouDi answers, 1 absent, 3 stuck)
//   probe --role sub --topic current_command --require-zero-copy   (Fast DDS data-sharing proof)
//   probe --role sub --topic status --wait-event incompatible      (QoS mismatch reported)
//   probe --role sub --topic measured_state --require-iox    (every sample came over iceoryx)
//   probe --role pub --topic status --expect-incompatible          (writer side of the same)
// Topics: measured_state, current_command (fast_path), supervisor_telemetry (telemetry), status
// (supervision, with string fields: the subscriber checks name == "probe-<tag>").
// Transport flags: --transport-config FILE, --domain N, --shm on|off|auto, ... (--help lists them).
// Exit codes: 0 success, 1 check failed, 2 configuration/transport error, 3 SHM/loans required
// but not in use.

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <thread>
#include <vector>

#include "hdrive/cli/arg_parser.h"
#include "hdrive/transport/messages.h"
#include "hdrive/transport/participant.h"
#include "hdrive/transport/reader.h"
#include "hdrive/transport/roudi.h"
#include "hdrive/transport/writer.h"

namespace {

using namespace hdrive::transport;
using Clock = std::chrono::steady_clock;
using std::chrono::duration;

struct Options {
  std::string role;
  std::string topic = "measured_state";
  long count = 100;
  double rate = 100.0;    // [Hz]
  double timeout = 20.0;  // [s] subscriber: give up after this
  double linger = 1.0;    // [s] publisher: stay alive after the last sample
  double match_timeout = 10.0;
  long tag = 1;
  long silent_after = -1;
  std::string wait_event;
  bool require_shm = false;
  bool require_loans = false;
  bool require_zero_copy = false;
  bool require_iox = false;
  bool expect_incompatible = false;
};

// Options and transport flags on one parser; the transport settings resolve after it: defaults,
// --transport-config (or HDRIVE_TRANSPORT_CONFIG), environment, flags.
hdrive::cli::ParseOutcome parse(int argc, char** argv, Options& o, TransportFlags& flags) {
  hdrive::cli::ArgParser p("hdrive-transport-probe", "A publisher or subscriber of one hdrive topic for the transport tests.");
  int count = static_cast<int>(o.count), tag = static_cast<int>(o.tag), silent_after = static_cast<int>(o.silent_after);
  p.choice("role", &o.role, {"pub", "sub", "check-roudi"}, "what to be (required)");
  p.choice("topic", &o.topic, {"measured_state", "current_command", "supervisor_telemetry", "status"}, "the topic (default measured_state)");
  p.option("count", &count, "N", "samples to publish or receive (pub: 0 = until killed)", 0);
  p.option("rate", &o.rate, "HZ", "publishing rate", 1e-3);
  p.option("timeout", &o.timeout, "S", "subscriber: give up after S", 0.0);
  p.option("linger", &o.linger, "S", "publisher: stay alive after the last sample", 0.0);
  p.option("match-timeout", &o.match_timeout, "S", "how long to wait for a match", 0.0);
  p.option("tag", &tag, "N", "carried in every sample; the subscriber counts the others as foreign");
  p.option("silent-after", &silent_after, "N", "publisher: stop writing after N samples, stay alive", -1);
  p.option("wait-event", &o.wait_event, "EVENT", "subscriber: wait for liveliness|deadline|incompatible");
  p.flag("require-shm", &o.require_shm, "exit 3 unless shared memory is in use");
  p.flag("require-loans", &o.require_loans, "exit 3 unless loans are in use");
  p.flag("require-zero-copy", &o.require_zero_copy, "exit 3 unless Fast DDS data sharing is in use");
  p.flag("require-iox", &o.require_iox, "exit 3 unless every sample came over iceoryx");
  p.flag("expect-incompatible", &o.expect_incompatible, "publisher: expect a QoS mismatch");
  add_transport_flags(p, flags, /*config_file_flag=*/true);
  const auto r = p.parse(argc, argv);
  if (r.run && o.role.empty()) {
    std::fprintf(stderr, "hdrive-transport-probe: --role pub|sub|check-roudi is required\n");
    return {false, 2};
  }
  o.count = count;
  o.tag = tag;
  o.silent_after = silent_after;
  return r;
}

std::chrono::nanoseconds seconds(double s) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(duration<double>(s));
}

void print_flush(const char* fmt, auto... args) {
  std::printf(fmt, args...);
  std::fflush(stdout);
}

// Publishes o.count samples of T at o.rate, filled by fill(sample, i); count 0 = until killed.
template <class T, class Fill>
int publish(Participant& p, const Options& o, Fill fill) {
  Writer<T> w(p);
  print_flush("role=pub topic=%s shm=%d loans=%d\n", std::string(w.topic().name).c_str(), w.shm_in_use() ? 1 : 0,
              w.loans_in_use() ? 1 : 0);
  if ((o.require_shm && !w.shm_in_use()) || (o.require_loans && !w.loans_in_use())) return 3;
  if (o.expect_incompatible) {
    // A reader with incompatible QoS must show up in the counters and never match.
    const auto end = Clock::now() + seconds(o.match_timeout);
    while (w.status().incompatible_qos == 0 && Clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::this_thread::sleep_for(seconds(o.linger));
    const WriterStatus st = w.status();
    print_flush("incompatible_qos=%llu matched=%d\n", static_cast<unsigned long long>(st.incompatible_qos), st.matched_readers);
    return st.incompatible_qos > 0 && st.matched_readers == 0 ? 0 : 1;
  }
  if (!w.wait_for_match(1, seconds(o.match_timeout))) {
    print_flush("error=no_match\n");
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // let iceoryx connect the subscriber
  const auto period = seconds(1.0 / o.rate);
  auto next = Clock::now();
  long published = 0;
  long failed = 0;
  std::int32_t network_max = 0;  // readers leave as soon as they have all samples
  for (long i = 0; o.count == 0 || i < o.count; ++i) {
    if (o.silent_after >= 0 && i >= o.silent_after) break;
    Loan<T> loan = w.loan();
    if (!loan) {
      ++failed;
    } else {
      fill(*loan, i);
      if (w.publish(std::move(loan)) == WriteResult::ok) ++published; else ++failed;
    }
    network_max = std::max(network_max, w.status().network_readers);
    next += period;
    std::this_thread::sleep_until(next);
  }
  print_flush("published=%ld failed=%ld\n", published, failed);
  const WriterStatus st = w.status();
  print_flush("iox_samples=%llu dds_samples=%llu network_readers=%d\n", static_cast<unsigned long long>(st.iox_samples),
              static_cast<unsigned long long>(st.dds_samples), network_max);
  std::this_thread::sleep_for(seconds(o.linger));
  if (o.require_iox && (st.iox_samples != static_cast<unsigned long long>(published) || st.dds_samples != 0)) return 3;
  return failed == 0 ? 0 : 1;
}

// Receives o.count samples of a seq-numbered topic whose `tag` field (a double) carries o.tag;
// checks order (seq 0..count-1) and, with --require-zero-copy, that the last take read in place
// from a shared-memory segment.
template <class T, class Tag>
int subscribe_seq(Participant& p, const Options& o, Tag tag) {
  Reader<T> r(p);
  print_flush("role=sub topic=%s shm=%d ready=1\n", std::string(r.topic().name).c_str(), r.shm_in_use() ? 1 : 0);
  if (o.require_shm && !r.shm_in_use()) return 3;
  std::array<T, 16> buf{};
  long received = 0, gaps = 0, foreign = 0, zero_copy_takes = 0;
  unsigned long long expected = 0;
  long long first = -1, last = -1;
  const auto end = Clock::now() + seconds(o.timeout);
  while (received < o.count && Clock::now() < end) {
    const WaitResult wr = r.wait_for_data(std::chrono::milliseconds(100));
    if (wr == WaitResult::error) return 2;
    if (wr == WaitResult::timeout) continue;
    const std::size_t n = r.take(buf);
    if (n > 0 && o.require_zero_copy && r.last_take_was_zero_copy()) ++zero_copy_takes;
    for (std::size_t k = 0; k < n; ++k) {
      const T& s = buf[k];
      if (static_cast<long>(tag(s)) != o.tag) {
        ++foreign;
        continue;
      }
      if (s.seq != expected) ++gaps;
      if (first < 0) first = static_cast<long long>(s.seq);
      last = static_cast<long long>(s.seq);
      expected = s.seq + 1;
      ++received;
    }
  }
  const ReaderStatus st = r.status();
  print_flush("received=%ld first=%lld last=%lld gaps=%ld foreign=%ld in_order=%d matched=%d zero_copy_takes=%ld\n", received,
              first, last, gaps, foreign, gaps == 0 ? 1 : 0, st.matched_writers, zero_copy_takes);
  print_flush("iox_samples=%llu dds_samples=%llu dds_local_dropped=%llu\n", static_cast<unsigned long long>(st.iox_samples),
              static_cast<unsigned long long>(st.dds_samples), static_cast<unsigned long long>(st.dds_local_dropped));
  if (o.require_zero_copy && zero_copy_takes == 0) return 3;
  if (o.require_iox && (st.iox_samples < static_cast<unsigned long long>(received) || st.dds_samples != 0)) return 3;
  return (received == o.count && gaps == 0 && foreign == 0 && first == 0) ? 0 : 1;
}

int subscribe_status(Participant& p, const Options& o) {
  Reader<hdrive_msg_ServiceStatus> r(p);
  print_flush("role=sub topic=%s shm=%d ready=1\n", std::string(r.topic().name).c_str(), r.shm_in_use() ? 1 : 0);
  std::array<hdrive_msg_ServiceStatus, 4> buf{};
  long received = 0;
  long bad_name = 0;
  const std::string want = "probe-" + std::to_string(o.tag);
  const auto end = Clock::now() + seconds(o.timeout);
  while (Clock::now() < end) {
    const WaitResult wr = r.wait_for_data(std::chrono::milliseconds(50));
    if (wr == WaitResult::error) return 2;
    const long before = received;
    if (wr == WaitResult::data) {
      const std::size_t n = r.take(buf);
      for (std::size_t k = 0; k < n; ++k) bad_name += want == buf[k].name ? 0 : 1;
      received += static_cast<long>(n);
    }
    if (before == 0 && received > 0) print_flush("first_sample=1 heartbeat=%llu name=%s\n", buf[0].heartbeat, buf[0].name);
    const ReaderStatus st = r.status();
    if (o.wait_event == "incompatible" && st.incompatible_qos > 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      const ReaderStatus s2 = r.status();
      print_flush("event=incompatible_qos incompatible_qos=%llu matched=%d received=%ld\n",
                  static_cast<unsigned long long>(s2.incompatible_qos), s2.matched_writers, received);
      return s2.matched_writers == 0 && received == 0 ? 0 : 1;
    }
    if (received == 0) continue;
    if (o.wait_event == "liveliness" && st.liveliness_lost > 0 && st.alive_writers == 0) {
      print_flush("event=liveliness_lost received=%ld alive=%d not_alive=%d peer_lost=%d\n", received, st.alive_writers,
                  st.not_alive_writers, st.peer_lost() ? 1 : 0);
      return 0;
    }
    if (o.wait_event == "deadline" && st.deadline_missed > 0) {
      print_flush("event=deadline_missed received=%ld alive=%d deadline_missed=%llu liveliness_lost=%llu\n", received,
                  st.alive_writers, static_cast<unsigned long long>(st.deadline_missed),
                  static_cast<unsigned long long>(st.liveliness_lost));
      return st.alive_writers >= 1 && st.liveliness_lost == 0 ? 0 : 1;
    }
    if (o.wait_event.empty() && received >= o.count) break;
  }
  print_flush("event=none received=%ld bad_name=%ld\n", received, bad_name);
  return o.wait_event.empty() && received >= o.count && bad_name == 0 ? 0 : 1;
}

int run(int argc, char** argv) {
  Options o;
  TransportFlags flags;
  if (const auto r = parse(argc, argv, o, flags); !r.run) return r.exit_code;
  const TransportConfig config = flags.resolve();
  if (o.role == "check-roudi") {  // 0 answering, 1 absent, 3 stuck
    if (!roudi_reachable(config.roudi_socket)) return 1;
    return roudi_stuck(config.roudi_socket) ? 3 : 0;
  }
  Participant participant(config);
  print_flush("domain=%u participant_shm=%d\n", config.domain, participant.shm_enabled() ? 1 : 0);
  const double tag = static_cast<double>(o.tag);
  if (o.topic == "current_command") {
    if (o.role == "sub") return subscribe_seq<hdrive_msg_CurrentCommand>(participant, o, [](const hdrive_msg_CurrentCommand& s) { return s.i_x; });
    return publish<hdrive_msg_CurrentCommand>(participant, o, [&](hdrive_msg_CurrentCommand& s, long i) {
      s.seq = static_cast<unsigned long long>(i);
      s.measured_seq = s.seq;
      s.enable = true;
      s.i_x = tag;
    });
  }
  if (o.topic == "supervisor_telemetry") {
    if (o.role == "sub")
      return subscribe_seq<hdrive_msg_SupervisorTelemetry>(participant, o, [](const hdrive_msg_SupervisorTelemetry& s) { return s.r_x_ref; });
    return publish<hdrive_msg_SupervisorTelemetry>(participant, o, [&](hdrive_msg_SupervisorTelemetry& s, long i) {
      s.seq = static_cast<unsigned long long>(i);
      s.t = static_cast<double>(i) / o.rate;
      s.state = hdrive_msg_SUPERVISOR_RUNNING;
      s.r_x_ref = tag;
    });
  }
  if (o.topic == "measured_state") {
    if (o.role == "sub") return subscribe_seq<hdrive_msg_MeasuredState>(participant, o, [](const hdrive_msg_MeasuredState& s) { return s.x; });
    return publish<hdrive_msg_MeasuredState>(participant, o, [&](hdrive_msg_MeasuredState& s, long i) {
      s.seq = static_cast<unsigned long long>(i);
      s.t = static_cast<double>(i) / o.rate;
      s.source = hdrive_msg_PLANT_SOURCE_SIM;
      s.x = static_cast<double>(o.tag);
    });
  }
  if (o.role == "sub") return subscribe_status(participant, o);
  return publish<hdrive_msg_ServiceStatus>(participant, o, [&](hdrive_msg_ServiceStatus& s, long i) {
    s.service_id = static_cast<std::uint32_t>(o.tag);
    std::snprintf(s.name, sizeof s.name, "probe-%ld", o.tag);
    std::snprintf(s.detail, sizeof s.detail, "heartbeat %ld from the transport probe", i);
    s.lifecycle = hdrive_msg_LIFECYCLE_ACTIVE;
    s.heartbeat = static_cast<unsigned long long>(i);
  });
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "hdrive-transport-probe: configuration error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hdrive-transport-probe: %s\n", e.what());
    return 2;
  }
}
