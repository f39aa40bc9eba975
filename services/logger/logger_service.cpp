#include "logger_service.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>
#include <tuple>

#include "hdrive/log/async_log_writer.h"
#include "hdrive/log/log_rows.h"
#include "hdrive/nodes/log_backpressure.h"
#include "hdrive/params/plant_params.h"
#include "hdrive/runtime/periodic_timer.h"
#include "hdrive/service/endpoints.h"
#include "hdrive/service/graph_wiring.h"
#include "hdrive/signals/event_codes.h"
#include "hdrive/signals/reflect.h"

namespace hdrive::services {
namespace {

using namespace std::chrono;

template <typename T>
constexpr bool has_seq() {
  bool found = false;
  T probe{};
  signals::Reflect<T>::visit(probe, [&](const char* name, const char*, const char*, const auto&) {
    found = found || std::string_view(name) == "seq";
  });
  return found;
}

/// One topic: its reader, its table and its sequence tracking.
template <typename T>
class TopicRecorder {
 public:
  TopicRecorder(transport::Participant& p, log::AsyncLogWriter& w, std::size_t ring_rows)
      : sub_(p), writer_(w), table_(w.add_table(log::table_spec<T>(), ring_rows)) {}

  /// Moves every pending sample into the log; `now` stamps messages without a t field.
  std::size_t drain(double now) {
    return sub_.take_each([&](const T& msg) {
      if constexpr (requires { msg.seq; }) {
        // Events carry a per-service seq: only the single-writer topics are gap-checked.
        if constexpr (!std::is_same_v<T, signals::Event>) {
          if (seen_ && msg.seq != expected_) {
            ++gaps_;
            (void)writer_.push_gap(table_, msg.t, static_cast<std::int64_t>(expected_), static_cast<std::int64_t>(msg.seq));
          }
          expected_ = msg.seq + 1;
          seen_ = true;
        }
      }
      (void)writer_.push(table_, log::to_row(msg, row_, now));
      ++rows_;
      if constexpr (std::is_same_v<T, signals::MeasuredState>) newest_ = msg.seq;
    });
  }
  /// The newest seq taken (MeasuredState only); none before the first sample.
  [[nodiscard]] std::optional<std::uint64_t> newest() const { return newest_; }
  [[nodiscard]] std::uint64_t gaps() const { return gaps_; }
  [[nodiscard]] std::uint64_t rows() const { return rows_; }
  [[nodiscard]] std::string_view name() const { return signals::Reflect<T>::topic; }

 private:
  service::Subscriber<T> sub_;
  log::AsyncLogWriter& writer_;
  log::TableHandle table_;
  log::Row row_{};
  std::uint64_t expected_ = 0, gaps_ = 0, rows_ = 0;
  std::optional<std::uint64_t> newest_;
  bool seen_ = false;
};

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

template <typename... T>
using Recorders = std::tuple<std::unique_ptr<TopicRecorder<T>>...>;

/// Status fault and event code of a storage failure of the log file.
constexpr std::uint32_t kLogStorageFailed = signals::code(signals::EventCode::log_storage_failed);

}  // namespace

void apply_launcher_environment(service::DeploymentConfig& d) {
  if (const char* out = std::getenv("HDRIVE_LOG_OUT"); out != nullptr && *out != '\0') {
    d.log_path = out;
    d.log_overwrite = false;
  }
  if (const char* note = std::getenv("HDRIVE_LOG_NOTE"); note != nullptr) d.launch_note = note;
}

int run_logger(service::ServiceContext& ctx) {
  const service::DeploymentConfig& d = ctx.deployment;
  if (d.log_overwrite) std::filesystem::remove(d.log_path);
  log::AsyncOptions options;
  // 8 s of samples at the configured rate absorb a stalled disk without dropping.
  options.ring_rows = static_cast<std::size_t>(8.0 * d.simulation.rate) + 1024;
  log::AsyncLogWriter writer(d.log_path, options);
  writer.set_meta("config", read_file(d.path));
  writer.set_meta("config_path", d.path);
  // What the event table's and the status table's codes mean (SELECT ... JOIN _event_codes).
  std::vector<log::LogWriter::Code> codes;
  for (const auto& e : signals::kEventCodes) codes.push_back({e.code, e.name, e.meaning});
  writer.add_codes("_event_codes", codes);
  if (!d.launch_note.empty()) writer.set_meta("launch_note", d.launch_note);
  writer.set_meta("timing", service::timing_name(d.timing));
  writer.set_meta("experiment", d.simulation.experiment);
  writer.set_meta("controller", nodes::controller_label(d.simulation));
  if (!d.simulation.controller_config.empty()) writer.set_meta("controller_config", d.simulation.controller_config);
  writer.set_meta("rate_hz", std::to_string(d.simulation.rate));
  writer.set_meta("plant_params", d.simulation.plant == nodes::PlantKind::tilt4 ? to_yaml(d.simulation.tilt4)
                                                                              : to_yaml(d.simulation.rigid3));
  writer.set_meta("controller_params", to_yaml(d.simulation.controller_model));

  transport::Participant& p = *ctx.participant;
  // One recorder per topic the topic table marks logged (idl/topics.table).
  auto recorders = std::apply(
      [&](auto... msg) {
        return std::make_tuple(std::make_unique<TopicRecorder<decltype(msg)>>(p, writer, 0)...);
      },
      signals::LoggedMessages{});
  // Progress for the lockstep plant source; the file writer keeps up while no table ring is more
  // than half full.
  service::Publisher<signals::LoggerProgress> progress(p);
  writer.start();
  (void)service::await_wiring(ctx);  // on a stop request the loop below ends at once
  std::fprintf(stderr, "hdrive-logger: recording to %s\n", d.log_path.c_str());

  const double t0 = runtime::monotonic_now();
  auto drain_all = [&] {
    const double now = runtime::monotonic_now() - t0;
    std::size_t n = 0;
    std::apply([&](auto&... r) { ((n += r->drain(now)), ...); }, recorders);
    return n;
  };
  nodes::ProgressReporter reporter;
  const auto& measured = *std::get<std::unique_ptr<TopicRecorder<signals::MeasuredState>>>(recorders);
  auto report = [&](bool idle) {
    // A failed file does not hold a lockstep plant source back: its rows are lost either way.
    const bool queue_ok = writer.failure() != log::StorageFailure::none || writer.fullest_ring() < 0.5;
    if (auto m = reporter.update(measured.newest(), queue_ok, idle, runtime::monotonic_now())) progress.publish(*m);
  };
  // Built before the loop; static because the status reporter keeps the pointers until it stops,
  // after this function returns.
  static const std::string disk_full_text = "disk full: rows for " + d.log_path + " are lost from now on (counted)";
  static const std::string io_error_text = "I/O error: rows for " + d.log_path + " are lost from now on (counted)";
  bool failure_reported = false;
  while (!ctx.stop_requested()) {
    const std::size_t n = drain_all();
    report(n == 0);
    // The take loop goes on after a storage failure: no publisher may wait for this reader.
    if (const log::StorageFailure f = writer.failure(); f != log::StorageFailure::none && !failure_reported) {
      const char* text = f == log::StorageFailure::disk_full ? disk_full_text.c_str() : io_error_text.c_str();
      ctx.status->set_fault(kLogStorageFailed, text);
      ctx.status->post_event(signals::Severity::error, kLogStorageFailed, text, runtime::monotonic_now() - t0);
      failure_reported = true;
    }
    if (n == 0) std::this_thread::sleep_for(milliseconds(1));
  }
  // Samples already delivered are still taken after the stop request.
  for (int i = 0; i < 20 && drain_all() > 0; ++i) {
  }
  std::uint64_t gaps = 0, rows = 0;
  std::apply([&](auto&... r) { ((gaps += r->gaps(), rows += r->rows()), ...); }, recorders);
  (void)writer.set_meta("sequence_gaps", std::to_string(gaps));
  (void)writer.set_meta("rows_dropped", std::to_string(writer.dropped()));
  writer.stop();
  if (writer.failure() != log::StorageFailure::none) {
    std::fprintf(stderr,
                 "hdrive-logger: %s is incomplete: %s; it holds every row committed before, %llu rows lost; "
                 "%s: %s\n",
                 d.log_path.c_str(), writer.failure_message().c_str(), static_cast<unsigned long long>(writer.lost()),
                 writer.loss_recorded() ? "recorded in _meta storage_loss" : "not recorded in the file",
                 writer.loss_json().c_str());
    return kExitLogIncomplete;
  }
  std::fprintf(stderr, "hdrive-logger: %s complete: %llu rows, %llu sequence gaps, %llu dropped\n",
               d.log_path.c_str(), static_cast<unsigned long long>(rows), static_cast<unsigned long long>(gaps),
               static_cast<unsigned long long>(writer.dropped()));
  return 0;
}

}  // namespace hdrive::services
