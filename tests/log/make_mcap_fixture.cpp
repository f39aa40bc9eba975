// Writes a small run log with LogWriter in the logger's schema for the MCAP export test
// (test_mcap_export.py): measured samples with one NaN (stored as NULL), events (TEXT, with a
// quote and a newline to escape), a parameter update and the _meta of a run.
// Usage: make_mcap_fixture OUT.db
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>

#include "hdrive/log/log_writer.h"
#include "hdrive/log/log_rows.h"

int main(int argc, char** argv) {
  using namespace hdrive;
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_mcap_fixture OUT.db\n");
    return 2;
  }
  try {
    log::LogWriter w(argv[1]);
    w.set_meta("config", "graph: {rate: 1000}\n");
    w.set_meta("note", "fixture of tests/log/test_mcap_export.py");
    log::Row row;
    const log::TableHandle measured = w.add_table(log::table_spec<signals::MeasuredState>());
    for (int k = 0; k < 50; ++k) {
      signals::MeasuredState m{};
      m.seq = static_cast<signals::u64>(k);
      m.t = 0.001 * k;
      m.source = signals::PlantSource::sim;
      m.x = 0.3 + 1e-3 * std::sin(0.1 * k);
      m.theta = k == 7 ? std::numeric_limits<double>::quiet_NaN() : 0.01 * k;  // a NaN sample
      w.append(measured, log::to_row(m, row));
    }
    const log::TableHandle events = w.add_table(log::table_spec<signals::Event>());
    const char* texts[] = {"sim: plant source sim active", "supervisor: fault latched: \"tracking\"\nsecond line"};
    for (int k = 0; k < 2; ++k) {
      signals::Event e{};
      e.seq = static_cast<signals::u64>(k);
      e.t = 0.01 + 0.02 * k;
      e.severity = k ? signals::Severity::error : signals::Severity::info;
      e.code = static_cast<signals::u32>(10 + k);
      e.message.assign(texts[k]);
      w.append(events, log::to_row(e, row));
    }
    w.close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_mcap_fixture: %s\n", e.what());
    return 1;
  }
  return 0;
}
