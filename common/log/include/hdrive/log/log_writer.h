// LogWriter: writes one run log, a SQLite file laid out as docs/log-format.md describes.
// Offline/background code: it allocates and throws (std::runtime_error naming the file for I/O
// failures, std::invalid_argument for rows that do not match their table). The real-time side
// uses AsyncLogWriter, whose push never blocks, allocates or throws.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

#include "hdrive/log/table_spec.h"
#include "hdrive/log/value.h"

namespace hdrive::log {

/// When appended rows are committed. A transaction is open from the first uncommitted row until
/// commit_rows rows were appended or commit_interval passed since it opened (checked on append),
/// or flush()/close(). Committed rows survive a crash of the process (WAL, synchronous=NORMAL)
/// unless write_once is set.
struct WriterOptions {
  std::size_t commit_rows = 10000;
  std::chrono::duration<double> commit_interval{1.0};  // [s]
  bool overwrite = false;  // false: refuse to open an existing file
  /// Rows of a table (without TEXT columns) inserted by one multi-row INSERT: appended rows wait
  /// in memory (pending) until batch_rows of that table are there or the transaction commits.
  /// The table's rows, their order and rowids are the same for every batch_rows; a batch costs
  /// one statement execution instead of batch_rows (hdrive simulate: 64; 1: a statement per row).
  std::size_t batch_rows = 1;
  /// A file written once by a process that can simply run again (hdrive simulate, studies):
  /// rollback journal in memory, synchronous=OFF, so every page is written once and never
  /// synced; WAL writes it twice (log, then checkpoint). A crash of the process or the machine
  /// before close() may leave the file unreadable; a storage failure still rolls back the open
  /// transaction (the journal is in memory). The rows and their values are those of the default.
  bool write_once = false;
  /// With write_once: the rows of tables without TEXT columns are encoded by the writer itself
  /// into SQLite's table pages (the records an INSERT stores, the same rowids) instead of going
  /// through INSERT statements, a tenth of the instructions per row. The pages wait in an
  /// unlinked side file (`<path>-pages`) and join the file in close(): until then those tables
  /// are empty in the file and their rows pending (flush() does not commit them); a crash before
  /// close() leaves them empty, a storage failure in close() leaves them empty and their rows lost.
  bool direct_pages = false;
};

/// Why the file stopped growing: SQLite reported SQLITE_FULL (disk or quota full, or the journal
/// could not grow) or an SQLITE_IOERR (the storage failed).
enum class StorageFailure { none, disk_full, io_error };
/// "disk full", "I/O error" ("" for none).
std::string_view storage_failure_name(StorageFailure failure) noexcept;

/// Thrown by LogWriter on a storage failure. The open transaction was rolled back: the file keeps
/// every committed row, and the rows of that transaction are counted in counts().lost.
class StorageError : public std::runtime_error {
 public:
  StorageError(StorageFailure kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  [[nodiscard]] StorageFailure kind() const noexcept { return kind_; }

 private:
  StorageFailure kind_;
};

/// Where a row stands in its table: its t and, for a table with an INTEGER column named seq, its seq.
struct RowMark {
  double t = 0.0;
  std::optional<std::int64_t> seq;
};

/// The mark of a row of values: row[0] as t, row[*seq_column] as seq (INTEGER or REAL cells).
RowMark row_mark(std::span<const Value> row, std::optional<std::size_t> seq_column) noexcept;
/// The index of spec's INTEGER column named seq, if it has one.
std::optional<std::size_t> seq_column(const TableSpec& spec) noexcept;

/// The fate of the rows handed to one table (or to _gaps): each is committed, pending in the open
/// transaction, or lost (a storage failure rolled back its transaction or refused it).
struct TableCounts {
  std::uint64_t committed = 0;
  std::uint64_t pending = 0;
  std::uint64_t lost = 0;
  std::optional<RowMark> first_lost;  ///< the earliest lost row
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
  /// Every call that writes throws StorageError (see there) when the disk is full or fails.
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

  /// One named code of a lookup table (e.g. the event codes of signals/event_codes.h).
  struct Code {
    std::int64_t code;
    std::string_view name;
    std::string_view meaning;
  };
  /// Creates `table`(code INTEGER PRIMARY KEY, name TEXT, meaning TEXT) holding `codes`, so a
  /// query can name what a table's integer codes mean (e.g. `_event_codes` beside `event`).
  /// Throws std::runtime_error if a table of that name exists.
  void add_codes(std::string_view table, std::span<const Code> codes);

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
  /// Flushes and closes the file (idempotent). Afterwards every other call throws. The connection
  /// is closed even when the final commit meets a storage failure (then StorageError is thrown).
  /// When SQLite cannot fold the WAL into the main file (disk full), it leaves `<path>-wal` and
  /// `<path>-shm` beside it: the three files together hold every committed row.
  void close();

  const std::string& path() const noexcept;
  /// Rows appended to every table so far (committed, pending or lost).
  std::uint64_t rows_written() const noexcept;
  /// What became of table's rows (throws std::invalid_argument for an unknown handle).
  TableCounts counts(TableHandle table) const;
  /// The same for the _gaps records.
  TableCounts gap_counts() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hdrive::log
