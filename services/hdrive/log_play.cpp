// hdrive log play: publishes a run log onto DDS again, at the run's pace, faster, as fast as
// possible or stepped, so the dashboard, `hdrive echo` and any DDS tool review a run as if it
// were live. Every table of a known message type is a topic (log::RowDecoder reads rows back
// as messages); samples go out in the order of their t.
#include <algorithm>
#include <cmath>
#include <limits>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "hdrive/cli/arg_parser.h"
#include "hdrive/log/log_reader.h"
#include "hdrive/runtime/stop_signal.h"
#include "hdrive/nodes/log_backpressure.h"
#include "hdrive/service/endpoints.h"
#include "hdrive/service/logger_pacing.h"
#include "hdrive/log/log_rows.h"
#include "operator_client.h"
#include "subcommands.h"
#include "tool_transport.h"

namespace hdrive::tool {
namespace {

using namespace std::chrono;

/// Topics that drive the rig or steer the graph: replayed only when asked (--include-commands),
/// since a servo, a plant source or a bridge on the domain would act on them.
bool commands_topic(std::string_view table) {
  return table == "current_command" || table == "servo_setpoint" || table == "operator_command" ||
         table == "parameter_update" || table == "plant_selection";
}

/// One table as one topic: its rows, read back as messages, and their writer.
class Track {
 public:
  virtual ~Track() = default;
  virtual std::size_t rows() const = 0;
  virtual double t(std::size_t row) const = 0;
  virtual void publish(std::size_t row) = 0;
  virtual double seq(std::size_t row) const = 0;
  virtual std::int32_t readers() = 0;
  virtual const std::string& name() const = 0;
};

/// The measured_state seq of a row, for pacing by the logger (NaN in other tables).
double measured_seq(const log::TableData& table, std::size_t row) {
  if (table.topic != "measured_state") return std::numeric_limits<double>::quiet_NaN();
  return table.column("seq").values[row];
}

template <typename T>
class TableTrack final : public Track {
 public:
  TableTrack(transport::Participant& p, log::TableData table)
      : table_(std::move(table)), decode_(table_), t_(table_.column("t")), writer_(p) {}
  std::size_t rows() const override { return table_.rows(); }
  double t(std::size_t row) const override { return t_.values[row]; }
  void publish(std::size_t row) override { (void)writer_.publish(decode_(row)); }
  std::int32_t readers() override { return writer_.writer().status().matched_readers; }
  double seq(std::size_t row) const override { return measured_seq(table_, row); }
  const std::string& name() const override { return table_.topic; }

 private:
  log::TableData table_;
  log::RowDecoder<T> decode_;
  const log::ColumnData& t_;
  service::Publisher<T> writer_;
};

struct Sample {
  double t;
  std::size_t track, row;
};

}  // namespace

int play(int argc, const char* const* argv) {
  std::string file, topics;
  double speed = 1.0, match_timeout = 5.0;
  int step = 0;
  bool include_commands = false, force = false, quiet = false;
  cli::ArgParser p("hdrive log play",
                   "Publishes a run log onto DDS again, each table a topic, samples in the order of their t:\n"
                   "at the run's pace (--speed 1), faster, as fast as possible (--speed 0) or --step N samples\n"
                   "per Enter. It refuses a domain where a plant source, servo or supervisor runs (unless\n"
                   "--force; a logger may run: to record the replay) and leaves out the\n"
                   "topics that drive the rig (current_command, servo_setpoint, operator commands, parameters,\n"
                   "plant selection) unless --include-commands.");
  p.positional("FILE", &file, "run log (SQLite)");
  p.option("speed", &speed, "X", "pace as a multiple of the run's (default 1; 0: as fast as possible)", 0.0, 1e6);
  p.option("step", &step, "N", "interactive: N samples per Enter on stdin (default 0: off)", 0, 100000000);
  p.option("topics", &topics, "LIST", "only these comma-separated tables (default: every known one)");
  p.option("match-timeout", &match_timeout, "S", "how long to wait for a reader of every topic (default 5)", 0.0, 600.0);
  p.flag("include-commands", &include_commands, "also the topics that drive the rig (see above)");
  p.flag("force", &force, "play even where services are running");
  p.flag("quiet", &quiet, "no progress line");
  transport::TransportFlags flags;
  add_tool_transport(p, flags);
  p.epilog("Example: hdrive log play run.db --speed 4 --topics measured_state,plant_truth --domain 7");
  if (const auto r = p.parse(argc, argv); !r.run) return r.exit_code;
  const auto transport = tool_transport(p, flags);
  if (!transport) return 2;
  const transport::TransportConfig& tc = *transport;

  const log::LogReader reader(file);
  const std::vector<std::string> wanted = split_list(topics);
  for (const std::string& w : wanted) {
    const auto all = reader.topics();
    if (std::find(all.begin(), all.end(), w) == all.end()) {
      std::fprintf(stderr, "hdrive log play: %s has no table %s (hdrive log topics %s)\n", file.c_str(), w.c_str(), file.c_str());
      return 2;
    }
  }
  runtime::install_stop_handlers();
  // Deep histories, as the logger's readers have (service::deepen_histories): a burst of the
  // replay is repaired from them instead of lost.
  transport::TransportConfig deep = tc;
  deep.qos.fast_path_depth = deep.qos.telemetry_depth = tc.shm == transport::ShmMode::off ? 1024 : 200;
  transport::Participant participant(deep);
  if (!force) {
    // Recorders and viewers (logger, telemetry) may run: recording a replay is a use of it.
    for (const auto& s : collect_status(participant, milliseconds(1200))) {
      const std::string_view who = s.name.view();
      if (s.lifecycle == signals::Lifecycle::finalized || who == "logger" || who == "telemetry") continue;
      std::fprintf(stderr,
                   "hdrive log play: hdrive-%s runs on domain %u: a replay there would feed a live graph. "
                   "Play on another --domain, or --force.\n",
                   std::string(s.name.view()).c_str(), tc.domain);
      return 1;
    }
  }
  std::vector<std::unique_ptr<Track>> tracks;
  for (const std::string& table : reader.topics()) {
    if (!wanted.empty() && std::find(wanted.begin(), wanted.end(), table) == wanted.end()) continue;
    if (commands_topic(table) && !include_commands) {
      if (!wanted.empty())
        std::fprintf(stderr, "hdrive log play: %s left out (it drives the rig): add --include-commands\n", table.c_str());
      continue;
    }
    signals::for_each_message([&]<typename T>() {
      if (signals::table_name(signals::Reflect<T>::topic) == table)
        tracks.push_back(std::make_unique<TableTrack<T>>(participant, reader.read(table)));
    });
  }
  if (tracks.empty()) {
    std::fprintf(stderr, "hdrive log play: nothing to play in %s\n", file.c_str());
    return 1;
  }
  std::vector<Sample> order;
  for (std::size_t k = 0; k < tracks.size(); ++k)
    for (std::size_t r = 0; r < tracks[k]->rows(); ++r) order.push_back({tracks[k]->t(r), k, r});
  std::stable_sort(order.begin(), order.end(), [](const Sample& a, const Sample& b) { return a.t < b.t; });

  // A sample nobody reads is lost: wait for a reader of every topic (or the timeout).
  const auto give_up = steady_clock::now() + duration_cast<steady_clock::duration>(duration<double>(match_timeout));
  for (auto& tr : tracks) {
    while (tr->readers() == 0 && steady_clock::now() < give_up) std::this_thread::sleep_for(milliseconds(20));
    if (tr->readers() == 0) std::fprintf(stderr, "hdrive log play: no reader of hdrive/%s: playing it anyway\n", tr->name().c_str());
  }
  std::this_thread::sleep_for(milliseconds(300));  // each reader matched on its side too

  // As fast as possible, but never faster than a logger records: it paces the replay as it
  // paces a lockstep sim (nodes/log_backpressure.h), when one is there.
  service::Subscriber<signals::LoggerProgress> progress(participant);
  std::this_thread::sleep_for(milliseconds(200));
  bool paced = speed == 0.0 && step == 0 && progress.reader().status().matched_writers > 0;
  const auto window = static_cast<std::uint64_t>(deep.qos.fast_path_depth - 2);
  nodes::LogBackpressure backpressure(window);
  double first_seq = -1.0;
  const double t0 = order.front().t;
  const auto wall0 = steady_clock::now();
  std::size_t published = 0;
  for (const Sample& s : order) {
    if (runtime::stop_requested()) break;
    if (step > 0 && published % static_cast<std::size_t>(step) == 0 && published > 0) {
      std::fprintf(stderr, "hdrive log play: t = %.4f s, %zu of %zu samples: Enter for %d more\n", s.t, published, order.size(), step);
      std::string line;
      if (!std::getline(std::cin, line)) break;
    } else if (step == 0 && speed > 0.0) {
      std::this_thread::sleep_until(wall0 + duration_cast<steady_clock::duration>(duration<double>((s.t - t0) / speed)));
    }
    // The run's first sample may be any seq: until the logger's first report, the window counts from it.
    const double k = tracks[s.track]->seq(s.row);
    if (std::isfinite(k) && first_seq < 0.0) first_seq = k;
    auto caught_up = [&] {
      return backpressure.recorded_until() > 0 ? backpressure.may_publish(static_cast<std::uint64_t>(k))
                                               : k - first_seq < static_cast<double>(window);
    };
    if (paced && std::isfinite(k) && k >= 0.0 && !service::wait_for_logger(progress, backpressure, caught_up, 2.0)) {
      std::fprintf(stderr, "hdrive log play: the logger stopped reporting progress: no longer waiting for it\n");
      paced = false;
    }
    tracks[s.track]->publish(s.row);
    ++published;
  }
  std::this_thread::sleep_for(milliseconds(500));  // reliable delivery before the participant goes
  if (!quiet)
    std::fprintf(stderr, "hdrive log play: %zu samples of %zu topics published, %.3f s of the run\n", published,
                 tracks.size(), order.back().t - t0);
  return 0;
}

}  // namespace hdrive::tool
