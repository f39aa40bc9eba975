#include "hdrive/sim/logged_run.h"

#include <chrono>
#include <cstdio>
#include <optional>

#include "hdrive/log/log_writer.h"

namespace hdrive::sim {

LoggedRun run_logged(const nodes::SimulationConfig& config, const std::string& path, const LoggedRunOptions& options) {
  ClosedLoop loop(config);
  log::WriterOptions writer_options;
  writer_options.overwrite = options.overwrite;
  writer_options.batch_rows = kSimulationBatchRows;
  writer_options.write_once = true;  // a failed run is run again
  writer_options.direct_pages = options.direct_pages;  // the numeric tables past SQLite's INSERT (issue 16)
  log::LogWriter writer(path, writer_options);
  for (const auto& [key, value] : options.meta) writer.set_meta(key, value);
  RunLog runlog(writer, options.log);
  // Scheduled parameter changes (issue 13): the parameter_change table, as the graph's logger has it.
  std::optional<log::TableHandle> changes;
  if (!config.schedule.empty()) changes = writer.add_table(log::table_spec<signals::ParameterChange>());
  log::Row change_row{};
  SampleRecord record;
  const auto wall0 = std::chrono::steady_clock::now();
  auto last_progress = wall0;
  while (loop.step(record)) {
    runlog.write(record);
    if (changes) {
      for (const signals::ParameterChange& c : loop.changes()) writer.append(*changes, log::to_row(c, change_row));
    }
    if (options.progress) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_progress > std::chrono::seconds(2)) {
        std::fprintf(stderr, "hdrive simulate: t = %.2f of %.2f s\n", record.measured.t, loop.duration());
        last_progress = now;
      }
    }
  }
  runlog.finish(record);
  LoggedRun r;
  r.fault = loop.supervisor().state() == signals::SupervisorState::fault;
  if (r.fault) r.fault_reason = loop.supervisor().fault_reason();
  if (options.record_fault) writer.set_meta("supervisor_fault", r.fault_reason);
  writer.close();
  r.simulated = loop.duration();
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}

}  // namespace hdrive::sim
