// hdrive-bench-plant: the plant source of the service graph (what hdrive-sim does: SimNode on
// sim::make_plant, hdrive/measured_state out, hdrive/current_command in) with a stopwatch on
// every cycle, so the closed loop through the real hdrive-servo and hdrive-supervisor processes
// can be timed from the one place that sees both ends of it.
//   publishes  hdrive/measured_state, hdrive/plant_truth
//   subscribes hdrive/current_command, hdrive/logger_progress (lockstep)
//
// Per cycle k (all CLOCK_MONOTONIC):
//   deadline_k   the absolute deadline runtime::PeriodicTimer woke the loop for (realtime)
//   wake_k       when wait_next() returned: wake_k - deadline_k is cyclictest's figure
//   published_k  just before measured_state k is published
//   command_k    when the current_command answering seq k was taken (waiting on the reader
//                with the next deadline as limit, instead of sleeping)
// loop latency = command_k - published_k (plant -> servo/supervisor -> servo -> plant);
// servo period jitter = |(command_k - command_{k-1}) - T|, the servo's output period seen here;
// a missed deadline = a grid deadline whose sample got no command by 5 % of a period before the
// next sample was due (the next grid point after its publication: runtime::PeriodicTimer skips deadlines that passed
// while the plant slept, as hdrive-sim's does), or one the plant woke too late for (skipped). A late
// command still gets its arrival stamped on cycle k, so the latency percentiles include late answers. Lockstep: no timer, the next
// sample goes out as soon as the command arrived (or lockstep_timeout passed) and, when the graph
// lists a logger, the logger has recorded all but the last lockstep_log_window samples: the
// pacing hdrive-sim obeys, so the figure is that of a graph whose log keeps every row.
//
// Recording starts `--warmup` cycles after SIGUSR1 (realtime: the script sends it once the
// supervisor accepted `start`) or after the first `--warmup` cycles (lockstep), lasts
// `--cycles` cycles, then one JSON line goes to stdout and the program exits.
//   hdrive-bench-plant --config graph.yaml --cycles 20000 --domain 80 --shm on
#include <signal.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "hdrive/cli/arg_parser.h"
#include "hdrive/control/experiments.h"
#include "hdrive/runtime/stop_signal.h"
#include "hdrive/nodes/sim_node.h"
#include "hdrive/runtime/periodic_timer.h"
#include "hdrive/runtime/realtime.h"
#include "hdrive/service/deployment.h"
#include "hdrive/service/endpoints.h"
#include "hdrive/service/graph_wiring.h"
#include "hdrive/service/logger_pacing.h"
#include "pingpong.h"

namespace {

using namespace std::chrono;
using namespace hdrive;
namespace bench = hdrive::bench;

std::atomic<bool> g_record{false};
void on_usr1(int) { g_record.store(true); }

/// The share of a period kept after the command wait for applying it and publishing the truth.
constexpr double kApplyGuard = 0.05;

struct Cycle {
  double deadline = 0, wake = 0, published = 0, command = 0;  ///< [s]; command 0: none in time
  double next_due = 0;                                         ///< [s] when sample k+1 is due (realtime)
  std::uint64_t skipped = 0;  ///< grid deadlines passed before this cycle's (the plant woke too late for them)
  bool enabled = false;                                        ///< the command enabled the amplifiers
};

struct PlantIo {
  explicit PlantIo(transport::Participant& p) : measured(p), truth(p), commands(p), progress(p) {}
  service::Publisher<signals::MeasuredState> measured;
  service::Publisher<signals::PlantTruth> truth;
  service::Subscriber<signals::CurrentCommand> commands;
  service::Subscriber<signals::LoggerProgress> progress;  // lockstep: the logger paces the plant, as it paces hdrive-sim
};

double process_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Late answers: the recorded cycles, indexed by seq - first (the first recorded seq).
struct LateBook {
  std::vector<Cycle>* rec = nullptr;
  std::size_t recorded = 0;
  std::uint64_t first = 0;
  std::uint64_t late = 0;
  /// A command for an older sample arrived at `now`: stamps it on its cycle if recorded.
  void arrived(std::uint64_t seq, double now) {
    ++late;
    if (recorded == 0 || seq < first || seq - first >= recorded) return;
    Cycle& c = (*rec)[seq - first];
    if (c.command <= 0) c.command = now;
  }
};

/// Waits until `limit` [s, monotonic] for the command answering `seq`; late answers to older
/// samples go to `book`. Returns the arrival time, 0 when none came in time.
double wait_command(PlantIo& io, std::uint64_t seq, double limit, signals::CurrentCommand& out, LateBook& book) {
  for (;;) {
    double arrival = 0;
    io.commands.take_each([&](const signals::CurrentCommand& c) {
      if (c.measured_seq == seq) {
        out = c;
        arrival = runtime::monotonic_now();
      } else if (c.measured_seq < seq) {
        book.arrived(c.measured_seq, runtime::monotonic_now());
      }
    });
    if (arrival > 0) return arrival;
    const double left = limit - runtime::monotonic_now();
    if (left <= 0) return 0;
    (void)io.commands.wait(duration_cast<nanoseconds>(duration<double>(left)));
  }
}

/// Polls until every reader of measured_state and the servo's command writer are matched.
bool wait_for_graph(PlantIo& io, const service::DeploymentConfig& d, double timeout) {
  const double give_up = runtime::monotonic_now() + timeout;
  const std::int32_t readers = service::measured_state_readers(d);
  const std::int32_t writers = service::lists(d, "servo") ? 1 : 0;
  while (io.measured.writer().status().matched_readers < readers ||
         io.commands.reader().status().matched_writers < writers) {
    if (runtime::stop_requested() || runtime::monotonic_now() > give_up) return false;
    std::this_thread::sleep_for(milliseconds(10));
  }
  return true;
}

// Where a stall sits in the run: the five answered cycles with the longest sample -> command
// time, as [cycle index, microseconds].
std::string slowest_cycles_json(const std::vector<Cycle>& rec) {
  std::vector<std::pair<double, std::size_t>> by_latency;
  for (std::size_t k = 0; k < rec.size(); ++k)
    if (rec[k].command > 0) by_latency.emplace_back(rec[k].command - rec[k].published, k);
  const std::size_t n = std::min<std::size_t>(5, by_latency.size());
  std::partial_sort(by_latency.begin(), by_latency.begin() + static_cast<std::ptrdiff_t>(n), by_latency.end(), std::greater<>());
  std::string out = "[";
  for (std::size_t i = 0; i < n; ++i)
    out += (i ? ", [" : "[") + std::to_string(by_latency[i].second) + ", " + std::to_string(std::lround(1e6 * by_latency[i].first)) + "]";
  return out + "]";
}

std::string results_json(const std::vector<Cycle>& rec, double period, bool lockstep, std::uint64_t late, double cpu_s) {
  std::vector<double> latency, wake, jitter;
  latency.reserve(rec.size());
  wake.reserve(rec.size());
  jitter.reserve(rec.size());
  std::size_t unanswered = 0, never = 0, enabled = 0;
  std::uint64_t skipped = 0;
  for (std::size_t k = 0; k < rec.size(); ++k) {
    const Cycle& c = rec[k];
    if (!lockstep) wake.push_back(1e6 * (c.wake - c.deadline));
    if (k > 0) skipped += c.skipped;
    enabled += c.enabled ? 1 : 0;
    // Unanswered: no answer before the next sample was due (lockstep: none within the timeout).
    // A late answer still counts in the latency; one that never came does not.
    if (c.command <= 0 || (!lockstep && c.command > c.next_due)) ++unanswered;
    if (c.command <= 0) {
      ++never;
      continue;
    }
    latency.push_back(1e6 * (c.command - c.published));
    if (k > 0 && rec[k - 1].command > 0) jitter.push_back(1e6 * std::fabs(c.command - rec[k - 1].command - period));
  }
  // Every grid deadline counts: a skipped one (the plant woke after it) had no sample at all.
  const std::uint64_t deadlines = rec.size() + skipped, missed = unanswered + skipped;
  const double wall = rec.back().wake - rec.front().wake;
  const double n = static_cast<double>(rec.size());
  char buf[640];
  std::snprintf(buf, sizeof buf,
                "\"timing\": \"%s\", \"rate_hz\": %.1f, \"cycles\": %zu, \"deadlines\": %llu, \"missed\": %llu, "
                "\"unanswered\": %zu, \"skipped_deadlines\": %llu, \"never_answered\": %zu, \"missed_per_million\": %.1f, "
                "\"late_commands\": %llu, \"enabled_fraction\": %.4f, \"wall_s\": %.3f, "
                "\"sim_s_per_wall_s\": %.3f, \"plant_cpu_percent\": %.2f",
                lockstep ? "lockstep" : "realtime", 1.0 / period, rec.size(), static_cast<unsigned long long>(deadlines),
                static_cast<unsigned long long>(missed), unanswered, static_cast<unsigned long long>(skipped), never,
                1e6 * static_cast<double>(missed) / static_cast<double>(deadlines), static_cast<unsigned long long>(late),
                static_cast<double>(enabled) / n, wall, wall > 0 ? n * period / wall : 0.0,
                wall > 0 ? 100.0 * cpu_s / wall : 0.0);
  std::string out = std::string("{") + buf + ", \"loop_latency_us\": " + bench::to_json(bench::summarize(latency)) +
                    ", \"servo_jitter_us\": " + bench::to_json(bench::summarize(jitter));
  if (!lockstep) out += ", \"wake_latency_us\": " + bench::to_json(bench::summarize(wake));
  return out + ", \"slowest_cycles\": " + slowest_cycles_json(rec) + "}";
}

int run(int argc, char** argv) {
  std::string config;
  int cycles = 20000, warmup = 1000;
  double start_timeout = 60.0;
  int rt_priority = 0, rt_cpu = -1;
  bool lock_memory = false;
  const double started = runtime::monotonic_now();
  cli::ArgParser p("hdrive-bench-plant",
                   "The plant source of the service graph with a stopwatch: times every sample -> command round\n"
                   "through the running servo and supervisor and prints one JSON line (bench/graph_plant.cpp).");
  p.option("config", &config, "FILE", "deployment file (rate, timing, experiment, plant; required)");
  p.option("cycles", &cycles, "N", "recorded cycles (default 20000)", 10, 100000000);
  p.option("warmup", &warmup, "N", "unrecorded cycles before recording (default 1000)", 0, 100000000);
  p.option("start-timeout", &start_timeout, "S", "give up when the graph or SIGUSR1 does not come (default 60)", 1.0, 3600.0);
  p.option("rt-priority", &rt_priority, "N", "SCHED_FIFO priority of the loop thread (0: SCHED_OTHER, default)", 0, 99);
  p.option("rt-cpu", &rt_cpu, "C", "pin the loop thread to CPU C (default: no pinning)", -1, 1023);
  p.flag("lock-memory", &lock_memory, "mlockall before the loop");
  transport::TransportFlags flags;  // applied after the file's transport section
  transport::add_transport_flags(p, flags);
  p.epilog("Realtime: recording starts --warmup cycles after SIGUSR1; lockstep: after --warmup cycles.");
  if (const auto r = p.parse(argc, argv); !r.run) return r.exit_code;
  if (config.empty()) {
    std::fprintf(stderr, "hdrive-bench-plant: --config FILE is required\n");
    return 2;
  }
  service::DeploymentConfig d = service::load_deployment(config);
  transport::apply_transport_environment(d.transport);
  flags.apply(d.transport);
  const bool lockstep = d.timing == service::Timing::lockstep;
  if (lockstep) service::deepen_histories(d);  // as run_service does for every service
  const double period = 1.0 / d.simulation.rate;

  runtime::install_stop_handlers();
  struct sigaction sa {};
  sa.sa_handler = on_usr1;
  sigaction(SIGUSR1, &sa, nullptr);
  if (lockstep) g_record.store(true);

  nodes::SimNode node(nodes::make_plant(d.simulation), nodes::sim_node_config(d.simulation));
  const auto experiment = experiment_by_name(d.simulation.experiment, period);
  if (!experiment) throw std::runtime_error("unknown experiment " + d.simulation.experiment);
  node.reset(link_state_of(experiment->x0));
  // As the services do (service_main.cpp): the middleware's threads off the loop CPU.
  if (rt_cpu >= 0) {
    if (const std::string problem = runtime::keep_off_loop_cpus({rt_cpu}); !problem.empty())
      std::fprintf(stderr, "hdrive-bench-plant: warning: %s\n", problem.c_str());
  }
  transport::Participant participant(d.transport);
  PlantIo io(participant);
  if (!wait_for_graph(io, d, start_timeout)) {
    std::fprintf(stderr, "hdrive-bench-plant: the servo/supervisor/logger did not match within %.0f s\n", start_timeout);
    return 1;
  }
  std::fprintf(stderr, "hdrive-bench-plant: %s at %.0f Hz, graph matched\n", service::timing_name(d.timing), d.simulation.rate);
  // As the services do: real-time settings on the loop thread only, after the participant exists.
  runtime::RealtimeConfig rt;
  if (rt_priority > 0) {
    rt.policy = runtime::SchedPolicy::fifo;
    rt.priority = rt_priority;
  }
  if (rt_cpu >= 0) rt.cpus = {rt_cpu};
  rt.lock_memory = lock_memory;
  for (const auto& w : runtime::apply_realtime(rt)) std::fprintf(stderr, "hdrive-bench-plant: warning: %s\n", w.c_str());

  std::vector<Cycle> rec(static_cast<std::size_t>(cycles));  // allocated before the loop
  std::size_t n = 0;
  long skip = -1;  // cycles left before recording; -1: recording not triggered yet
  LateBook book;
  book.rec = &rec;
  double cpu0 = 0;
  const double give_up = runtime::monotonic_now() + start_timeout;
  double first_sample = 0;  // [s] monotonic time of the first sample published
  runtime::PeriodicTimer timer(period);
  std::uint64_t skipped_before = 0;
  const std::size_t recorders = service::lockstep_recorders(d);
  bool pace_by_logger = lockstep && recorders > 0;
  nodes::LogBackpressure backpressure(service::lockstep_log_window(d), recorders > 0 ? recorders : 1);
  while (!runtime::stop_requested() && n < rec.size()) {
    Cycle c;
    if (pace_by_logger &&
        !service::wait_for_logger(io.progress, backpressure, [&] { return backpressure.may_publish(node.seq()); }, d.lockstep_timeout)) {
      std::fprintf(stderr, "hdrive-bench-plant: the recorders stopped reporting progress: no longer waiting for them\n");
      pace_by_logger = false;
    }
    if (lockstep) {
      c.wake = c.deadline = runtime::monotonic_now();
    } else {
      (void)timer.wait_next();
      c.wake = runtime::monotonic_now();
      c.deadline = timer.deadline();
      c.skipped = timer.missed() - skipped_before;
      skipped_before = timer.missed();
    }
    const signals::MeasuredState m = node.measure();
    c.published = runtime::monotonic_now();
    if (!lockstep) c.next_due = timer.upcoming();  // the next grid point: late samples keep the rest of their period
    if (first_sample == 0) first_sample = c.published;
    io.measured.publish(m);
    signals::CurrentCommand cmd;
    // Real time: stop waiting a little before the next sample is due, so that applying the
    // command and publishing the truth do not push the plant past its next deadline (the timer
    // would then skip it). A command later than that counts as missed: stricter, never kinder.
    const double limit = lockstep ? c.published + d.lockstep_timeout : c.next_due - kApplyGuard * period;
    c.command = wait_command(io, node.seq(), limit, cmd, book);
    if (c.command > 0) {
      c.enabled = cmd.enable;
      (void)node.apply(cmd);
    }
    io.truth.publish(node.truth());
    (void)node.advance();

    if (skip < 0 && g_record.load()) skip = warmup;
    if (skip == 0) {
      if (n == 0) {
        cpu0 = process_cpu_s();
        book.first = m.seq;
        book.late = 0;
      }
      rec[n++] = c;
      book.recorded = n;
    } else if (skip > 0) {
      --skip;
    } else if (c.wake > give_up) {
      std::fprintf(stderr, "hdrive-bench-plant: no SIGUSR1 within %.0f s\n", start_timeout);
      return 1;
    }
  }
  if (n < 2) return 1;
  rec.resize(n);
  std::string json = results_json(rec, period, lockstep, book.late, process_cpu_s() - cpu0);
  json.insert(json.size() - 1, ", \"startup_s\": " + std::to_string(first_sample - started));
  std::printf("%s\n", json.c_str());
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hdrive-bench-plant: %s\n", e.what());
    return 2;
  }
}
