// LogWriter: writes one run log, a SQLite file laid out as docs/log-format.md describes.
// Offline/background code: it allocates and throws (std::runtime_error naming the file for I/O
// failures, std::invalid_argument for rows that do not match their table). The real-time side
// uses AsyncLogWriter, whose push never blocks, allocates or throws.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "hdrive/log/table_spec.h"
#include "hdrive/log/value.h"

namespace hdrive::log {

/// When appended rows are committed. A transaction is open from the first uncommitted row until
/// commit_rows rows were appended or commit_interval passed since it opened (checked on append),
/// or flush()/close(). Committed rows survive a crash of the process (WAL, synchronous=NORMAL).
struct WriterOptions {
  std::size_t commit_rows = 10000;
  std::chrono::duration<double> commit_interval{1.0};  // [s]
  bool overwrite = false;  // false: refuse to open an existing file
};

/// Identifies a table of one LogWriter (or AsyncLogWriter); returned by add_table.
struct TableHandle {
  std::size_t index = 0;
};

class LogWriter {
 public:
  /// Creates the log file at path (WAL journal, synchronous=NORMAL) with its _meta, _columns
  /// and _gaps tables, and sets the meta keys format, software_version and start_time.
  /// Throws std::runtime_error naming path if it exists (unless options.overwrite) or cannot be
  /// created.
  explicit LogWriter(const std::string& path, WriterOptions options = {});
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;
  /// Flushes and closes; errors are swallowed (call close() to see them).
  ~LogWriter();

  /// Validates spec (see validate()), creates its table and documents its columns in _columns.
  /// Throws std::invalid_argument if spec is invalid or a table of that name exists.
  TableHandle add_table(const TableSpec& spec);
  const TableSpec& spec(TableHandle table) const;

  /// Inserts or replaces _meta(key, value), e.g. "config" -> the configuration's YAML text.
  void set_meta(std::string_view key, std::string_view value);

  /// Appends one row, row[i] going to column i. For tables whose columns are REAL or INTEGER.
  /// NaN is stored as NULL (and read back as NaN); doubles for INTEGER columns should be
  /// integral (SQLite keeps a non-integral one as REAL). Throws std::invalid_argument if the
  /// row's size is not the table's column count or the table has a TEXT column.
  void append(TableHandle table, std::span<const double> row);
  /// Appends one row of typed values: double into REAL/INTEGER, int64 into INTEGER/REAL,
  /// string_view into TEXT. Throws std::invalid_argument on a size or type mismatch.
  void append(TableHandle table, std::span<const Value> row);

  /// Records a sequence gap of topic (a table name) in _gaps: at time t the sample received had
  /// seq received_seq where expected_seq was expected.
  void record_gap(std::string_view topic, double t, std::int64_t expected_seq,
                  std::int64_t received_seq);

  /// Commits the open transaction, if any.
  void flush();
  /// Flushes and closes the file (idempotent). Afterwards every other call throws.
  void close();

  const std::string& path() const noexcept;
  /// Rows appended to every table so far.
  std::uint64_t rows_written() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hdrive::log
