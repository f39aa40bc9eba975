// hdrive-graph-injector: publishes crafted inputs into a running graph for tests/services.
//   --role setpoints  plays the supervisor (the graph runs without one): answers every
//                     hdrive/measured_state sample with a hdrive/servo_setpoint, valid hold at the
//                     first measured position, except during the bad cases (NaN in each field,
//                     huge and out-of-travel values, stale and future measured_seq), each lasting
//                     kCaseSamples samples between valid stretches. Set-point seq stays gap-free.
//   --role commands   sends hdrive/operator_command samples the supervisor must refuse (unknown
//                     kind value, unknown or empty experiment, start before enable, select-plant).
//   --role enums      (over Fast DDS, which neither checks nor refuses an enum value out of range)
//                     sends every topic that carries an enumeration samples with values no IDL
//                     enumerator names (kBadEnums): measured state numbered as the real source's
//                     next sample, supervisor telemetry, telemetry, plant selection, a status of
//                     its own, events and command acks, then operator commands and parameter
//                     requests (get, to servo and supervisor), each of which must be refused.
// Writes what it did to --cases FILE (one line per case: name first_measured_seq last_measured_seq,
// or name command_id) for the test to check against the log. Exit 0 when it ran to the end.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "hdrive/cli/arg_parser.h"
#include "hdrive/service/endpoints.h"
#include "hdrive/service/status_reporter.h"
#include "hdrive/signals/reflect.h"
#include "hdrive/signals/valid_enums.h"
#include "hdrive/transport/transport_config.h"

namespace {

using namespace std::chrono;
using namespace hdrive;

constexpr std::uint64_t kCaseSamples = 200;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct SetpointCase {
  std::string name;
  std::function<void(signals::ServoSetpoint&)> spoil;
};

std::vector<SetpointCase> setpoint_cases() {
  std::vector<SetpointCase> cases;
  signals::ServoSetpoint probe{};
  signals::Reflect<signals::ServoSetpoint>::visit(probe, [&](const char* name, const char*, const char*, const auto& f) {
    if constexpr (std::is_same_v<std::decay_t<decltype(f)>, double>) {
      const std::string field = name;
      cases.push_back({"nan_" + field, [field](signals::ServoSetpoint& s) {
                         signals::Reflect<signals::ServoSetpoint>::visit(s, [&](const char* n, const char*, const char*, auto& g) {
                           if constexpr (std::is_same_v<std::decay_t<decltype(g)>, double>) {
                             if (field == n) g = kNaN;
                           }
                         });
                       }});
    }
  });
  cases.push_back({"inf_x_i_ff", [](signals::ServoSetpoint& s) { s.x_i_ff = std::numeric_limits<double>::infinity(); }});
  cases.push_back({"huge_y1_i_ff", [](signals::ServoSetpoint& s) { s.y1_i_ff = 1e6; }});
  cases.push_back({"huge_x_pos", [](signals::ServoSetpoint& s) { s.x_pos = 1e300; }});
  cases.push_back({"out_of_travel_y", [](signals::ServoSetpoint& s) { s.y1_pos = s.y2_pos = 10.0; }});
  cases.push_back({"huge_velocity", [](signals::ServoSetpoint& s) { s.x_vel = s.y1_acc = 1e9; }});
  cases.push_back({"stale_measured_seq", [](signals::ServoSetpoint& s) { s.measured_seq -= s.measured_seq > 1000 ? 1000 : s.measured_seq; }});
  cases.push_back({"future_measured_seq", [](signals::ServoSetpoint& s) { s.measured_seq += 1000; }});
  cases.push_back({"max_measured_seq", [](signals::ServoSetpoint& s) { s.measured_seq = std::numeric_limits<std::uint64_t>::max(); }});
  return cases;
}

/// Waits up to 100 ms for measured samples: 1 when some are pending (`last_data` renewed), 0 when
/// none yet, -1 (reported) when none came for `timeout` s since `last_data`.
int await_measured(service::Subscriber<signals::MeasuredState>& measured, steady_clock::time_point& last_data, double timeout) {
  if (measured.wait(milliseconds(100))) {
    last_data = steady_clock::now();
    return 1;
  }
  if (steady_clock::now() - last_data <= duration<double>(timeout)) return 0;
  std::fprintf(stderr, "injector: no measured sample for %.0f s\n", timeout);
  return -1;
}

int run_setpoints(transport::Participant& p, std::ofstream& out, double timeout) {
  service::Subscriber<signals::MeasuredState> measured(p);
  service::Publisher<signals::ServoSetpoint> setpoints(p);
  const auto cases = setpoint_cases();
  const std::uint64_t lead = 1000;  // valid hold before the first case and between cases
  const std::uint64_t total = lead + cases.size() * (kCaseSamples + lead);
  std::uint64_t answered = 0, seq = 0;
  signals::MeasuredState first{};
  std::uint64_t first_seq = 0;
  auto last_data = steady_clock::now();
  while (answered < total) {
    const int got = await_measured(measured, last_data, timeout);
    if (got < 0) return 1;
    if (got == 0) continue;
    measured.take_each([&](const signals::MeasuredState& m) {
      // One take can hold several samples: never answer past the last case (cases[c] would be
      // out of range).
      if (answered >= total) return;
      if (answered == 0) {
        first = m;
        first_seq = m.seq;
      }
      signals::ServoSetpoint s{};
      s.seq = ++seq;
      s.t = m.t;
      s.measured_seq = m.seq;
      s.enable = s.valid = true;
      s.x_pos = first.x;
      s.y1_pos = first.y1;
      s.y2_pos = first.y2;
      const std::uint64_t k = answered;  // index of this answer
      if (k >= lead) {
        const std::uint64_t c = (k - lead) / (kCaseSamples + lead);
        const std::uint64_t in_case = (k - lead) % (kCaseSamples + lead);
        if (in_case < kCaseSamples) {
          cases[c].spoil(s);
          if (in_case == 0) out << cases[c].name << " " << m.seq;
          if (in_case == kCaseSamples - 1) out << " " << m.seq << "\n" << std::flush;
        }
      }
      (void)setpoints.publish(s);
      ++answered;
    });
  }
  std::fprintf(stderr, "injector: %llu set-points from measured seq %llu, %zu bad cases\n",
               static_cast<unsigned long long>(seq), static_cast<unsigned long long>(first_seq), cases.size());
  return 0;
}

int run_commands(transport::Participant& p, std::ofstream& out, double timeout) {
  service::Publisher<signals::OperatorCommand> commands(p);
  service::Subscriber<signals::CommandAck> acks(p);
  const auto deadline = steady_clock::now() + duration<double>(timeout);
  // Every reader of the commands (supervisor, logger, and the sim, which takes `reset` for its
  // command gate) must be matched, or the logger may miss the first ones (volatile durability).
  while (commands.writer().status().matched_readers < 3 || acks.reader().status().matched_writers < 1) {
    if (steady_clock::now() > deadline) {
      std::fprintf(stderr, "injector: no supervisor within %.0f s\n", timeout);
      return 1;
    }
    std::this_thread::sleep_for(milliseconds(10));
  }
  // Matched here is not yet matched on each reader's side (discovery is asymmetric).
  std::this_thread::sleep_for(milliseconds(500));
  struct Case {
    const char* name;
    std::int32_t kind;
    const char* argument;
  };
  const Case cases[] = {
      {"start_before_enable", static_cast<std::int32_t>(signals::CommandKind::start), "periodic"},
      {"unknown_kind_99", 99, ""},
      {"negative_kind", -1, ""},
      {"enable", static_cast<std::int32_t>(signals::CommandKind::enable), ""},
      {"unknown_experiment", static_cast<std::int32_t>(signals::CommandKind::start), "bogus"},
      {"empty_experiment", static_cast<std::int32_t>(signals::CommandKind::start), ""},
      {"long_experiment", static_cast<std::int32_t>(signals::CommandKind::start), "periodicperiodicperiodicperiodicperiodic"},
      {"select_plant_bogus", static_cast<std::int32_t>(signals::CommandKind::select_plant), "moon"},
      {"reset_without_fault", static_cast<std::int32_t>(signals::CommandKind::reset), ""},
      {"disable", static_cast<std::int32_t>(signals::CommandKind::disable), ""},
  };
  std::uint64_t id = 7000;
  for (const Case& c : cases) {
    signals::OperatorCommand cmd{};
    cmd.command_id = ++id;
    cmd.client_id = 4242;
    cmd.kind = static_cast<signals::CommandKind>(c.kind);
    cmd.argument.assign(c.argument);
    // DDS itself refuses an out-of-range enum value (Cyclone's serializer checks enum bounds):
    // such a command never reaches the supervisor. Record that and go on.
    if (!commands.publish(cmd)) {
      out << c.name << " " << cmd.command_id << " rejected_by_dds\n" << std::flush;
      continue;
    }
    bool acked = false;
    const auto ack_deadline = steady_clock::now() + seconds(5);
    while (!acked && steady_clock::now() < ack_deadline) {
      if (!acks.wait(milliseconds(100))) continue;
      acks.take_each([&](const signals::CommandAck& a) { acked = acked || a.command_id == cmd.command_id; });
    }
    out << c.name << " " << cmd.command_id << " sent\n" << std::flush;
    if (!acked) {
      std::fprintf(stderr, "injector: no ack for %s\n", c.name);
      return 1;
    }
  }
  return 0;
}

/// Wire values no enumerator of any enumeration in idl/hdrive.idl names.
constexpr std::int32_t kBadEnums[] = {8, 42, -1, std::numeric_limits<std::int32_t>::max(), std::numeric_limits<std::int32_t>::min()};
constexpr std::uint64_t kBadSamples = 250;  // per topic
constexpr std::uint64_t kBadEvery = 16;     // real measured samples per bad one: 2 s at 2 kHz, for hdrive status to see

template <typename E>
E bad_enum(std::uint64_t k) {
  return static_cast<E>(kBadEnums[k % std::size(kBadEnums)]);
}

/// The broadcast topics: one bad sample each per kBadEvery real measured samples, the fake measured state
/// numbered as the real source's next sample (it is seen by the servo and the supervisor first).
int send_bad_broadcasts(transport::Participant& p, std::ofstream& out, double timeout, int measured_readers,
                        service::Publisher<signals::ServiceStatus>& fake_status) {
  service::Subscriber<signals::MeasuredState> measured(p);
  service::Publisher<signals::MeasuredState> fake_measured(p);
  service::Publisher<signals::SupervisorTelemetry> fake_supervisor(p);
  service::Publisher<signals::Telemetry> fake_telemetry(p);
  service::Publisher<signals::PlantSelection> fake_selection(p);
  service::Publisher<signals::Event> fake_events(p);
  service::Publisher<signals::CommandAck> fake_acks(p);
  // The logger (one of the readers of each) must have matched: its file is the evidence.
  const auto deadline = steady_clock::now() + duration<double>(timeout);
  while (fake_measured.writer().status().matched_readers < measured_readers || fake_events.writer().status().matched_readers < 1) {
    if (steady_clock::now() > deadline) {
      std::fprintf(stderr, "injector: no reader of hdrive/measured_state within %.0f s\n", timeout);
      return 1;
    }
    std::this_thread::sleep_for(milliseconds(10));
  }
  std::this_thread::sleep_for(milliseconds(500));  // matched on the readers' side too
  out << "broadcasting" << std::endl;
  std::uint64_t k = 0, first = 0, real_seen = 0;
  auto last_data = steady_clock::now();
  while (k < kBadSamples) {
    const int got = await_measured(measured, last_data, timeout);
    if (got < 0) return 1;
    if (got == 0) continue;
    signals::MeasuredState newest{};
    bool real = false;
    measured.take_each([&](const signals::MeasuredState& m) {
      if (signals::valid_enums(m)) {  // our own fakes come back over the topic
        newest = m;
        real = true;
      }
    });
    if (!real || real_seen++ % kBadEvery != 0) continue;
    if (k == 0) first = newest.seq;
    signals::MeasuredState m = newest;
    m.seq = newest.seq + 1;
    m.x += 0.05;
    m.source = bad_enum<signals::PlantSource>(k);
    (void)fake_measured.publish(m);
    signals::SupervisorTelemetry st{};
    st.seq = st.measured_seq = m.seq;
    st.t = m.t;
    st.state = bad_enum<signals::SupervisorState>(k);
    (void)fake_supervisor.publish(st);
    signals::Telemetry tm{};
    tm.seq = tm.measured_seq = m.seq;
    tm.t = m.t;
    tm.source = bad_enum<signals::PlantSource>(k);
    tm.state = bad_enum<signals::SupervisorState>(k + 1);
    (void)fake_telemetry.publish(tm);
    signals::PlantSelection sel{};
    sel.selection = 1;
    sel.heartbeat = k;
    sel.source = bad_enum<signals::PlantSource>(k);
    (void)fake_selection.publish(sel);
    signals::ServiceStatus ss{};
    ss.service_id = service::service_id("enum-intruder");
    ss.name.assign("enum-intruder");
    ss.host.assign("nowhere");
    ss.lifecycle = bad_enum<signals::Lifecycle>(k);
    ss.heartbeat = k;
    (void)fake_status.publish(ss);
    signals::Event ev{};
    ev.seq = k + 1;
    ev.t = m.t;
    ev.service_id = ss.service_id;
    ev.severity = bad_enum<signals::Severity>(k);
    ev.code = 999;
    ev.message.assign("enum-intruder: an event of no severity");
    (void)fake_events.publish(ev);
    signals::CommandAck ack{};
    ack.command_id = 9000 + k;
    ack.client_id = 4343;
    ack.state = bad_enum<signals::SupervisorState>(k);
    ack.reason.assign("enum-intruder");
    (void)fake_acks.publish(ack);
    ++k;
  }
  out << "broadcasts " << kBadSamples << " " << first << "\n" << std::flush;
  return 0;
}

int run_enums(transport::Participant& p, std::ofstream& out, double timeout, int measured_readers) {
  // Its newest status (transient local) stays readable by a late `hdrive status` until the end.
  service::Publisher<signals::ServiceStatus> fake_status(p);
  if (const int rc = send_bad_broadcasts(p, out, timeout, measured_readers, fake_status); rc != 0) return rc;
  service::Publisher<signals::OperatorCommand> commands(p);
  service::Subscriber<signals::CommandAck> acks(p);
  service::Publisher<signals::ParameterRequest> requests(p);
  service::Subscriber<signals::ParameterAnswer> answers(p);
  const auto deadline = steady_clock::now() + duration<double>(timeout);
  while (acks.reader().status().matched_writers < 1 || requests.writer().status().matched_readers < 2 ||
         answers.reader().status().matched_writers < 2) {
    if (steady_clock::now() > deadline) {
      std::fprintf(stderr, "injector: no supervisor or servo within %.0f s\n", timeout);
      return 1;
    }
    std::this_thread::sleep_for(milliseconds(10));
  }
  std::this_thread::sleep_for(milliseconds(500));
  // One answer (ack or parameter answer) per request, each written down with what it said.
  std::uint64_t id = 8000;
  for (const std::int32_t kind : kBadEnums) {
    signals::OperatorCommand cmd{};
    cmd.command_id = ++id;
    cmd.client_id = 4343;
    cmd.kind = static_cast<signals::CommandKind>(kind);
    if (!commands.publish(cmd)) return 2;
    bool acked = false;
    const auto until = steady_clock::now() + seconds(5);
    while (!acked && steady_clock::now() < until) {
      if (!acks.wait(milliseconds(100))) continue;
      acks.take_each([&](const signals::CommandAck& a) {
        if (a.command_id != cmd.command_id) return;
        acked = true;
        out << "command " << cmd.command_id << " " << kind << " " << (a.accepted ? 1 : 0) << " " << a.reason.view() << "\n";
      });
    }
    if (!acked) {
      std::fprintf(stderr, "injector: no ack for command kind %d\n", kind);
      return 1;
    }
  }
  for (const char* target : {"servo", "supervisor"}) {
    for (const std::int32_t op : kBadEnums) {
      signals::ParameterRequest r{};
      r.request_id = ++id;
      r.client_id = 4343;
      r.client.assign("enum-intruder");
      r.service.assign(target);
      r.op = static_cast<signals::ParameterOp>(op);
      if (!requests.publish(r)) return 2;
      bool answered = false;
      const auto until = steady_clock::now() + seconds(5);
      while (!answered && steady_clock::now() < until) {
        if (!answers.wait(milliseconds(100))) continue;
        answers.take_each([&](const signals::ParameterAnswer& a) {
          if (a.request_id != r.request_id) return;
          if (!answered) {
            out << "param " << r.request_id << " " << target << " " << op << " " << (a.accepted ? 1 : 0) << " "
                << a.rule.view() << "\n";
          }
          answered = true;
        });
      }
      if (!answered) {
        std::fprintf(stderr, "injector: no answer from %s for op %d\n", target, op);
        return 1;
      }
    }
  }
  out << "done" << std::endl;
  std::this_thread::sleep_for(seconds(8));  // for the test's `hdrive status` (the status writer lives on)
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string role, cases_path = "cases.txt";
  double timeout = 20.0;
  int measured_readers = 3;  // --role enums: servo, supervisor, logger (and any witness)
  transport::TransportFlags flags;
  cli::ArgParser p("hdrive-graph-injector", "Publishes the graph tests' crafted samples and commands (tests/services/test_graph.py).");
  p.choice("role", &role, {"setpoints", "commands", "enums"}, "what to inject (required)");
  p.option("cases", &cases_path, "FILE", "where the cases go (default cases.txt)");
  p.option("timeout", &timeout, "S", "give up after S seconds (default 20)", 0.0);
  p.option("measured-readers", &measured_readers, "N", "--role enums: readers of measured_state to wait for (default 3)", 0);
  transport::add_transport_flags(p, flags, /*config_file_flag=*/true);
  if (const auto r = p.parse(argc, argv); !r.run) return r.exit_code;
  transport::TransportConfig tc;
  try {
    tc = flags.resolve();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hdrive-graph-injector: %s\n", e.what());
    return 2;
  }
  std::ofstream out(cases_path);
  transport::Participant participant(tc);
  if (role == "setpoints") return run_setpoints(participant, out, timeout);
  if (role == "commands") return run_commands(participant, out, timeout);
  if (role == "enums") return run_enums(participant, out, timeout, measured_readers);
  std::fprintf(stderr, "usage: hdrive-graph-injector --role setpoints|commands|enums [--cases FILE] [--timeout S] [--measured-readers N] [transport flags]\n");
  return 2;
}
