// Fuzz target: the run-log reader on corrupted files (common/log LogReader) and what
// `hdrive log quality` does with a log (read_quality_tables, run_quality, quality_json,
// format_quality). Input: the file's bytes, written to a scratch file. Documented errors:
// std::runtime_error (not SQLite, not an hdrive log, SQLite errors), std::invalid_argument
// (no such topic), std::out_of_range (a missing column).
#include <stdexcept>

#include "fuzz_support.h"
#include "hdrive/log/log_reader.h"
#include "hdrive/log/run_quality.h"

namespace {

void read_everything(const hdrive::log::LogReader& reader) {
  for (const std::string& topic : reader.topics()) {
    try {
      const hdrive::log::TableData t = reader.read(topic);
      for (const auto& c : t.columns) {
        if (c.values.size() != t.rows()) hdrive::fuzz::finding("columns of one table differ in length");
        if (!c.text.empty() && c.text.size() != t.rows()) hdrive::fuzz::finding("text column length differs");
      }
    } catch (const std::invalid_argument&) {
      // a table nobody documented in _columns
    }
  }
  (void)reader.meta("format");
  (void)reader.meta("config");
  (void)reader.gaps();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = hdrive::fuzz::write_scratch("log", ".db", data, size);
  // A WAL-mode header makes SQLite look for these beside the file: none from an earlier input.
  std::remove((path + "-wal").c_str());
  std::remove((path + "-shm").c_str());
  try {
    const hdrive::log::LogReader reader(path);
    try {
      read_everything(reader);
    } catch (const std::runtime_error&) {
      // a corrupted page or table: reported, the rest of the file unread
    }
    const hdrive::log::RunQuality q = hdrive::log::run_quality(hdrive::log::read_quality_tables(reader));
    (void)hdrive::log::quality_json(q);
    (void)hdrive::log::format_quality(q);
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {
  } catch (const std::out_of_range&) {
  }
  return 0;
}
