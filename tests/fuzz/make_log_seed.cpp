// Writes the log_reader seed (corpus/log_reader/seed-run.db): a tiny run log made by LogWriter
// with the tables `hdrive log quality` reads, in the logger's schema (log::table_spec), a
// few rows each and one gap. scripts/fuzz does not need it; it documents where the seed came
// from. Usage: make_log_seed OUT.db, then shrink it (docs/fuzzing.md "Seeds").
#include <cstdio>
#include <exception>

#include "hdrive/log/log_writer.h"
#include "hdrive/log/log_rows.h"

namespace {

using namespace hdrive;

template <typename T, typename F>
void table(log::LogWriter& w, int rows, F&& fill) {
  const log::TableHandle h = w.add_table(log::table_spec<T>());
  log::Row row;
  for (int k = 0; k < rows; ++k) {
    T msg{};
    fill(msg, k);
    w.append(h, log::to_row(msg, row, 0.001 * k));
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_log_seed OUT.db\n");
    return 2;
  }
  try {
    log::LogWriter w(argv[1]);
    w.set_meta("config", "graph: {rate: 1000}\n");
    constexpr int kRows = 4;
    table<signals::MeasuredState>(w, kRows, [](signals::MeasuredState& m, int k) {
      m.seq = static_cast<signals::u64>(k);
      m.t = 0.001 * k;
      m.source = signals::PlantSource::sim;
    });
    table<signals::CurrentCommand>(w, kRows - 1, [](signals::CurrentCommand& c, int k) {
      c.seq = c.measured_seq = static_cast<signals::u64>(k);
      c.enable = true;
      c.i_x = 0.5 * k;
    });
    table<signals::PlantTruth>(w, kRows, [](signals::PlantTruth& p, int k) {
      p.seq = static_cast<signals::u64>(k);
      p.r_x = 0.01 * k;
      p.i_x = k > 0 ? 0.5 * (k - 1) : 0.0;
    });
    table<signals::SupervisorTelemetry>(w, kRows, [](signals::SupervisorTelemetry& s, int k) {
      s.seq = s.measured_seq = static_cast<signals::u64>(k);
      s.t = 0.001 * k;
      s.state = k > 0 ? signals::SupervisorState::running : signals::SupervisorState::hold;
      s.r_x_ref = 0.01 * k;
    });
    table<signals::ParameterUpdate>(w, 1, [](signals::ParameterUpdate& u, int) {
      u.target.assign("bridge");
      u.name.assign("amp_fault");
      u.value = 1.0;
    });
    w.record_gap("measured_state", 0.002, 2, 3);
    w.close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_log_seed: %s\n", e.what());
    return 1;
  }
  return 0;
}
