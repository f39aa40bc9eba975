// hdrive-bench-log-rate: what common/log's AsyncLogWriter records without a drop.
//   flood: one producer pushes MeasuredState-shaped rows round-robin into `tables` tables as
//          fast as it can for `seconds`; reports rows offered, accepted, dropped and the rate
//          the background thread wrote them to SQLite (rows_written over push + final drain):
//          the writer's sustained capacity.
//   paced: `rate` Hz x `tables` tables (one row per table per tick, absolute-deadline sleeps)
//          for `seconds`; reports drops and the process CPU (getrusage user+sys / wall), i.e.
//          the logger's cost at the loop rate.
// Prints one JSON line. The log file goes to --out (deleted afterwards unless --keep).
#include <sys/resource.h>
#include <time.h>

#include <array>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "hdrive/cli/arg_parser.h"
#include "hdrive/log/async_log_writer.h"
#include "hdrive/log/log_rows.h"
#include "hdrive/signals/messages.h"
#include "pingpong.h"

namespace {

namespace lg = hdrive::log;
using hdrive::bench::monotonic_now;

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  const auto s = [](const timeval& tv) { return static_cast<double>(tv.tv_sec) + 1e-6 * static_cast<double>(tv.tv_usec); };
  return s(u.ru_utime) + s(u.ru_stime);
}

struct Tables {
  std::vector<lg::TableHandle> handles;
  std::size_t columns = 0;
};

Tables add_tables(lg::AsyncLogWriter& w, int n) {
  Tables t;
  for (int i = 0; i < n; ++i) {
    lg::TableSpec spec = hdrive::log::table_spec<hdrive::signals::MeasuredState>();
    spec.name.append(1, '_').append(std::to_string(i));
    t.columns = spec.columns.size();
    t.handles.push_back(w.add_table(spec));
  }
  return t;
}

void sleep_until(double t) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t);
  ts.tv_nsec = static_cast<long>((t - static_cast<double>(ts.tv_sec)) * 1e9);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}

int run(int argc, char** argv) {
  std::string mode = "flood", out = "/tmp/hdrive-bench-log.db";
  double seconds = 2.0, rate = 2000.0;
  int tables = 6;
  bool keep = false;
  hdrive::cli::ArgParser p("hdrive-bench-log-rate", "AsyncLogWriter throughput (flood) and cost at a fixed rate (paced).");
  p.choice("mode", &mode, {"flood", "paced"}, "flood: as fast as possible; paced: --rate Hz per table");
  p.option("seconds", &seconds, "S", "push duration (default 2)", 0.1, 600.0);
  p.option("rate", &rate, "HZ", "paced: rows per second per table (default 2000)", 1.0, 100000.0);
  p.option("tables", &tables, "N", "tables (topics) pushed (default 6)", 1, 32);
  p.option("out", &out, "FILE", "log file (default /tmp/hdrive-bench-log.db; overwritten)");
  p.flag("keep", &keep, "keep the log file");
  if (const auto o = p.parse(argc, argv); !o.run) return o.exit_code;

  lg::AsyncOptions opt;
  opt.writer.overwrite = true;
  lg::AsyncLogWriter writer(out, opt);
  const Tables tb = add_tables(writer, tables);
  writer.start();

  std::vector<double> row(tb.columns, 0.0);
  std::uint64_t offered = 0, accepted = 0;
  const double cpu0 = cpu_seconds();
  const double t0 = monotonic_now();
  const double t_end = t0 + seconds;
  if (mode == "flood") {
    while (monotonic_now() < t_end) {
      for (int burst = 0; burst < 64; ++burst) {  // read the clock every 64 rounds only
        for (const auto h : tb.handles) {
          row[0] = static_cast<double>(offered);
          ++offered;
          if (writer.push(h, row) == lg::PushStatus::ok) ++accepted;
        }
      }
    }
  } else {
    const double period = 1.0 / rate;
    for (std::uint64_t k = 1; t0 + static_cast<double>(k) * period < t_end; ++k) {
      sleep_until(t0 + static_cast<double>(k) * period);
      for (const auto h : tb.handles) {
        row[0] = static_cast<double>(k) * period;
        ++offered;
        if (writer.push(h, row) == lg::PushStatus::ok) ++accepted;
      }
    }
  }
  const double t_pushed = monotonic_now();
  const double cpu_pushed = cpu_seconds();
  writer.stop();
  const double t_done = monotonic_now();
  const double cpu_done = cpu_seconds();

  const double push_wall = t_pushed - t0, total_wall = t_done - t0;
  std::printf("{\"mode\": \"%s\", \"tables\": %d, \"columns\": %zu, \"seconds\": %.3f, \"offered\": %llu, "
              "\"accepted\": %llu, \"dropped\": %llu, \"rows_written\": %llu, \"offered_rows_per_s\": %.0f, "
              "\"written_rows_per_s\": %.0f, \"drain_s\": %.3f, \"cpu_percent_while_pushing\": %.2f, "
              "\"cpu_percent_total\": %.2f}\n",
              mode.c_str(), tables, tb.columns, push_wall, static_cast<unsigned long long>(offered),
              static_cast<unsigned long long>(accepted), static_cast<unsigned long long>(writer.dropped()),
              static_cast<unsigned long long>(writer.rows_written()), static_cast<double>(offered) / push_wall,
              static_cast<double>(writer.rows_written()) / total_wall, t_done - t_pushed,
              100.0 * (cpu_pushed - cpu0) / push_wall, 100.0 * (cpu_done - cpu0) / total_wall);
  if (!keep) {
    std::error_code ec;
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(out + suffix, ec);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "log-rate: %s\n", e.what());
    return 2;
  }
}
