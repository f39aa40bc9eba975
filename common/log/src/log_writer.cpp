#include "hdrive/log/log_writer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "sqlite_db.h"
#include "table_pages.h"

namespace hdrive::log {

namespace {

using Clock = std::chrono::steady_clock;

/// Format identifier stored in _meta("format"); bump the number on incompatible changes.
constexpr std::string_view kFormat = "hdrive-log 1";

std::string utc_now_iso8601() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

/// NaN -> NULL (SQLite would store NULL anyway; doing it explicitly makes the rule visible).
int bind_double(sqlite3_stmt* stmt, int index, double value) noexcept {
  return std::isnan(value) ? sqlite3_bind_null(stmt, index)
                           : sqlite3_bind_double(stmt, index, value);
}

double number(const Value& v) noexcept {
  if (const double* d = std::get_if<double>(&v)) return *d;
  if (const std::int64_t* n = std::get_if<std::int64_t>(&v)) return static_cast<double>(*n);
  return std::nan("");
}

/// A double that holds an integer as int64 (none for NaN, infinities and out-of-range values).
std::optional<std::int64_t> integral(double d) noexcept {
  if (!(std::fabs(d) < 9.2e18)) return std::nullopt;
  return static_cast<std::int64_t>(d);
}

}  // namespace

struct LogWriter::Impl {
  /// Rows of one table (or of _gaps) on their way into the file.
  struct Counter {
    TableCounts counts;
    RowMark first_pending;

    void add_pending(const RowMark& mark) {
      if (counts.pending++ == 0) first_pending = mark;
    }
    void commit() {
      counts.committed += counts.pending;
      counts.pending = 0;
    }
    void abandon() {
      if (counts.pending == 0) return;
      if (!counts.first_lost) counts.first_lost = first_pending;
      counts.lost += counts.pending;
      counts.pending = 0;
    }
  };

  struct Table {
    TableSpec spec;
    detail::Statement insert;
    bool has_text = false;
    std::optional<std::size_t> seq_column;  // an INTEGER column named seq
    detail::Statement insert_batch;          // batch_rows rows per statement (batch_rows > 1, no TEXT)
    std::vector<Value> batched;              // cells of the rows waiting for insert_batch
  };

  [[nodiscard]] bool batches(const Table& t) const { return options.batch_rows > 1 && !t.has_text; }

  /// Binds cell as the single-row path does (NaN -> NULL), so batching stores the same values.
  static void bind_cell(sqlite3_stmt* stmt, int index, const Value& v) noexcept {
    if (const double* d = std::get_if<double>(&v)) {
      bind_double(stmt, index, *d);
    } else {
      sqlite3_bind_int64(stmt, index, std::get<std::int64_t>(v));
    }
  }

  Impl(const std::string& file, WriterOptions opts)
      : options(opts), db(file, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, "cannot create log file"), path(file) {}

  /// Refuses (or, with options.overwrite, removes) an existing file, then opens a new one.
  static std::unique_ptr<Impl> create(const std::string& path, const WriterOptions& options) {
    std::error_code ec;
    if (std::filesystem::exists(path, ec)) {
      if (!options.overwrite) {
        throw std::runtime_error("hdrive::log: log file '" + path +
                                 "' already exists (refusing to overwrite a run log)");
      }
      for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix, ec);
    }
    if (options.direct_pages && !options.write_once) {
      throw std::invalid_argument("hdrive::log: direct_pages needs write_once ('" + path + "')");
    }
    return std::make_unique<Impl>(path, options);
  }

  void check_open() const {
    if (!db.is_open()) throw std::logic_error("hdrive::log: log '" + db.path() + "' is closed");
  }

  void check_handle(TableHandle handle) const {
    if (handle.index >= counters.size()) {
      throw std::invalid_argument("hdrive::log: no table #" + std::to_string(handle.index) +
                                  " in '" + db.path() + "'");
    }
  }

  const Table& table(TableHandle handle) const {
    check_open();
    check_handle(handle);
    return tables[handle.index];
  }

  void check_size(const Table& t, std::size_t size) const {
    if (size != t.spec.columns.size()) {
      throw std::invalid_argument("hdrive::log: table '" + t.spec.name + "' has " +
                                  std::to_string(t.spec.columns.size()) +
                                  " columns, the row has " + std::to_string(size) + " values");
    }
  }

  /// Throws what SQLite reported; on a storage failure the open transaction is rolled back
  /// first and its rows are counted lost.
  [[noreturn]] void fail(std::string_view what) {
    try {
      db.fail(what);
    } catch (const StorageError&) {
      abandon_transaction();
      throw;
    }
  }

  void abandon_transaction() noexcept {
    // SQLite may already have rolled back (SQLITE_FULL, SQLITE_IOERR); a rollback needs no space.
    if (sqlite3_get_autocommit(db.get()) == 0) sqlite3_exec(db.get(), "ROLLBACK", nullptr, nullptr, nullptr);
    in_transaction = false;
    for (Table& t : tables) t.batched.clear();
    for (std::size_t i = 0; i < counters.size(); ++i) {
      if (!direct[i]) counters[i].abandon();  // direct rows are not in the transaction
    }
    gaps.abandon();
  }

  void begin_if_needed() {
    if (in_transaction) return;
    if (sqlite3_exec(db.get(), "BEGIN", nullptr, nullptr, nullptr) != SQLITE_OK) fail("beginning a transaction");
    in_transaction = true;
    rows_in_transaction = 0;
    transaction_start = Clock::now();
  }

  /// Steps a bound insert statement of table index holding `count` rows. Those rows count as
  /// pending before the step, so a storage failure counts them lost.
  void step_insert(std::size_t index, sqlite3_stmt* stmt, std::size_t count) {
    const int rc = sqlite3_step(stmt);
    sqlite3_reset(stmt);  // every parameter is bound again for the next row: no clear_bindings
    if (rc != SQLITE_DONE) {
      if (detail::storage_failure(rc) == StorageFailure::none) counters[index].counts.pending -= count;  // not in the file, not lost
      fail("appending to table '" + tables[index].spec.name + "'");
    }
  }

  /// Inserts the row bound to table index's single-row statement, or queues `row` for its batch
  /// statement; commits when the transaction is full or old enough.
  void insert(std::size_t index, const RowMark& mark, std::span<const Value> row = {}) {
    Table& t = tables[index];
    counters[index].add_pending(mark);
    if (batches(t)) {
      t.batched.insert(t.batched.end(), row.begin(), row.end());
      if (t.batched.size() == options.batch_rows * t.spec.columns.size()) insert_batched(index);
    } else {
      step_insert(index, t.insert.get(), 1);
    }
    ++rows;
    ++rows_in_transaction;
    if (rows_in_transaction >= options.commit_rows ||
        Clock::now() - transaction_start >= options.commit_interval) {
      commit();
    }
  }

  /// Inserts the queued rows of table index: a full batch with its multi-row statement, fewer
  /// (before a commit) one by one.
  void insert_batched(std::size_t index) {
    Table& t = tables[index];
    const std::size_t columns = t.spec.columns.size();
    const std::size_t count = t.batched.size() / columns;
    if (count == 0) return;
    if (count == options.batch_rows) {
      if (!t.insert_batch.get()) t.insert_batch = db.prepare(batch_insert_sql(t.spec, count));
      for (std::size_t i = 0; i < t.batched.size(); ++i) bind_cell(t.insert_batch.get(), static_cast<int>(i + 1), t.batched[i]);
      t.batched.clear();
      step_insert(index, t.insert_batch.get(), count);
      return;
    }
    std::vector<Value> rest;  // out of the queue first: a failing step must not leave rows to insert twice
    rest.swap(t.batched);
    for (std::size_t r = 0; r < count; ++r) {
      for (std::size_t i = 0; i < columns; ++i) bind_cell(t.insert.get(), static_cast<int>(i + 1), rest[r * columns + i]);
      step_insert(index, t.insert.get(), count - r);
    }
    rest.clear();
    t.batched.swap(rest);  // keep the capacity
  }

  static std::string batch_insert_sql(const TableSpec& spec, std::size_t count) {
    std::string row = "(?";
    for (std::size_t i = 1; i < spec.columns.size(); ++i) row += ", ?";
    row += ")";
    std::string sql = "INSERT INTO " + detail::quote(spec.name) + " VALUES" + row;
    for (std::size_t r = 1; r < count; ++r) sql += "," + row;
    return sql;
  }

  void commit() {
    if (!in_transaction) return;
    for (std::size_t i = 0; i < tables.size(); ++i) insert_batched(i);
    if (sqlite3_exec(db.get(), "COMMIT", nullptr, nullptr, nullptr) != SQLITE_OK) fail("committing");
    in_transaction = false;
    for (std::size_t i = 0; i < counters.size(); ++i) {
      if (!direct[i]) counters[i].commit();
    }
    gaps.commit();
  }

  /// Appends a direct table's row to its pages (pending until close()).
  template <typename Cell>
  void append_direct(std::size_t index, const RowMark& mark, std::span<const Cell> row) {
    if (direct_failed != StorageFailure::none) {
      throw StorageError(direct_failed, "hdrive::log: the table pages of '" + db.path() + "' could not be written (" +
                                            std::string(storage_failure_name(direct_failed)) + ")");
    }
    counters[index].add_pending(mark);
    ++rows;
    try {
      direct[index]->append(row, *spill);
    } catch (const StorageError& e) {
      direct_failed = e.kind();
      abandon_direct();
      throw;
    }
  }

  void abandon_direct() noexcept {
    for (std::size_t i = 0; i < counters.size(); ++i) {
      if (direct[i]) counters[i].abandon();
    }
  }

  /// After the connection closed: the direct tables' pages into the file.
  void write_direct() {
    if (!spill) return;
    std::vector<detail::TablePages*> pages;
    for (const auto& d : direct) {
      if (d) pages.push_back(d.get());
    }
    try {
      if (direct_failed == StorageFailure::none) detail::write_table_pages(path, page_size, *spill, pages);
    } catch (const StorageError&) {
      abandon_direct();
      spill.reset();
      throw;
    }
    spill.reset();
    if (direct_failed != StorageFailure::none) return;
    for (std::size_t i = 0; i < counters.size(); ++i) {
      if (direct[i]) counters[i].commit();
    }
  }

  WriterOptions options;
  detail::Db db;
  detail::Statement insert_meta;
  detail::Statement insert_gap;
  std::vector<Table> tables;
  std::vector<Counter> counters;  // one per table; kept after close()
  Counter gaps;
  bool in_transaction = false;
  std::size_t rows_in_transaction = 0;
  Clock::time_point transaction_start{};
  std::uint64_t rows = 0;
  // direct_pages: the side file, the page size, one TablePages per direct table (else null).
  std::string path;
  std::size_t page_size = 0;
  std::unique_ptr<detail::PageSpill> spill;
  std::vector<std::unique_ptr<detail::TablePages>> direct;
  StorageFailure direct_failed = StorageFailure::none;
};

LogWriter::LogWriter(const std::string& path, WriterOptions options)
    : impl_(Impl::create(path, options)) {
  detail::Db& db = impl_->db;
  db.exec(options.write_once ? "PRAGMA journal_mode=MEMORY" : "PRAGMA journal_mode=WAL");
  db.exec(options.write_once ? "PRAGMA synchronous=OFF" : "PRAGMA synchronous=NORMAL");
  // write_once: the schema, _columns and _meta in the first transaction, not a file write per
  // statement (a tenth of a reduced log's cost in hdrive simulate).
  if (options.write_once) impl_->begin_if_needed();
  db.exec("CREATE TABLE _meta(key TEXT PRIMARY KEY, value TEXT)");
  db.exec("CREATE TABLE _columns(topic TEXT, name TEXT, type TEXT, unit TEXT, description TEXT)");
  db.exec("CREATE TABLE _gaps(topic TEXT, t REAL, expected_seq INTEGER, received_seq INTEGER)");
  impl_->insert_meta = db.prepare("INSERT OR REPLACE INTO _meta(key, value) VALUES(?, ?)");
  impl_->insert_gap = db.prepare("INSERT INTO _gaps VALUES(?, ?, ?, ?)");
  set_meta("format", kFormat);
  set_meta("software_version", HDRIVE_VERSION);
  set_meta("start_time", utc_now_iso8601());
  if (options.direct_pages) {
    detail::Statement size = db.prepare("PRAGMA page_size");
    db.step(size);
    impl_->page_size = static_cast<std::size_t>(sqlite3_column_int64(size.get(), 0));
    if (impl_->page_size > 32768) throw std::runtime_error("hdrive::log: page size of '" + path + "' too large for direct_pages");
    impl_->spill = std::make_unique<detail::PageSpill>(path, impl_->page_size);
  }
}

LogWriter::~LogWriter() {
  try {
    close();
  } catch (...) {  // a destructor must not throw; close() reports errors to callers who ask
  }
}

TableHandle LogWriter::add_table(const TableSpec& spec) {
  impl_->check_open();
  validate(spec);
  for (const Impl::Table& t : impl_->tables) {
    if (t.spec.name == spec.name) {
      throw std::invalid_argument("hdrive::log: table '" + spec.name + "' added twice to '" +
                                  impl_->db.path() + "'");
    }
  }
  detail::Db& db = impl_->db;
  std::string create = "CREATE TABLE " + detail::quote(spec.name) + "(";
  std::string insert = "INSERT INTO " + detail::quote(spec.name) + " VALUES(";
  bool has_text = false;
  for (std::size_t i = 0; i < spec.columns.size(); ++i) {
    const ColumnSpec& c = spec.columns[i];
    create += (i ? ", " : "") + detail::quote(c.name) + " " + std::string(sql_type_name(c.type));
    insert += i ? ", ?" : "?";
    has_text = has_text || c.type == ColumnType::text;
  }
  db.exec(create + ")");
  detail::Statement document = db.prepare("INSERT INTO _columns VALUES(?, ?, ?, ?, ?)");
  for (const ColumnSpec& c : spec.columns) {
    sqlite3_stmt* stmt = document.get();
    detail::bind_text(stmt, 1, spec.name);
    detail::bind_text(stmt, 2, c.name);
    detail::bind_text(stmt, 3, sql_type_name(c.type));
    detail::bind_text(stmt, 4, c.unit);
    detail::bind_text(stmt, 5, c.description);
    db.step(document);
    sqlite3_reset(stmt);
  }
  impl_->tables.push_back({spec, db.prepare(insert + ")"), has_text, seq_column(spec), {}, {}});
  impl_->direct.emplace_back();
  if (impl_->spill && !has_text) {
    detail::Statement root = db.prepare("SELECT rootpage FROM sqlite_schema WHERE type = 'table' AND name = ?");
    detail::bind_text(root.get(), 1, spec.name);
    db.step(root);
    impl_->direct.back() = std::make_unique<detail::TablePages>(
        spec, static_cast<std::uint32_t>(sqlite3_column_int64(root.get(), 0)), impl_->page_size);
  }
  if (impl_->batches(impl_->tables.back())) impl_->tables.back().batched.reserve(impl_->options.batch_rows * spec.columns.size());
  impl_->counters.emplace_back();
  return TableHandle{impl_->tables.size() - 1};
}

const TableSpec& LogWriter::spec(TableHandle table) const { return impl_->table(table).spec; }

void LogWriter::set_meta(std::string_view key, std::string_view value) {
  impl_->check_open();
  sqlite3_stmt* stmt = impl_->insert_meta.get();
  detail::bind_text(stmt, 1, key);
  detail::bind_text(stmt, 2, value);
  const int rc = sqlite3_step(stmt);
  sqlite3_reset(stmt);
  if (rc != SQLITE_DONE) impl_->fail("setting meta '" + std::string(key) + "'");
}

void LogWriter::add_codes(std::string_view table, std::span<const Code> codes) {
  impl_->check_open();
  detail::Db& db = impl_->db;
  db.exec("CREATE TABLE " + detail::quote(std::string(table)) + "(code INTEGER PRIMARY KEY, name TEXT, meaning TEXT)");
  detail::Statement insert = db.prepare("INSERT INTO " + detail::quote(std::string(table)) + " VALUES(?, ?, ?)");
  for (const Code& c : codes) {
    sqlite3_bind_int64(insert.get(), 1, c.code);
    detail::bind_text(insert.get(), 2, c.name);
    detail::bind_text(insert.get(), 3, c.meaning);
    const int rc = sqlite3_step(insert.get());
    sqlite3_reset(insert.get());
    if (rc != SQLITE_DONE) impl_->fail("writing " + std::string(table));
  }
}

void LogWriter::append(TableHandle table, std::span<const double> row) {
  const Impl::Table& t = impl_->table(table);
  impl_->check_size(t, row.size());
  if (t.has_text) {
    throw std::invalid_argument("hdrive::log: table '" + t.spec.name +
                                "' has TEXT columns: append a row of Value");
  }
  const RowMark mark{row[0], t.seq_column ? integral(row[*t.seq_column]) : std::nullopt};
  if (impl_->direct[table.index]) {
    impl_->append_direct(table.index, mark, row);
    return;
  }
  impl_->begin_if_needed();
  if (impl_->batches(t)) {
    std::array<Value, kMaxColumns> cells;
    std::copy(row.begin(), row.end(), cells.begin());
    impl_->insert(table.index, mark, std::span<const Value>(cells.data(), row.size()));
    return;
  }
  for (std::size_t i = 0; i < row.size(); ++i) {
    bind_double(t.insert.get(), static_cast<int>(i + 1), row[i]);
  }
  impl_->insert(table.index, mark);
}

void LogWriter::append(TableHandle table, std::span<const Value> row) {
  const Impl::Table& t = impl_->table(table);
  impl_->check_size(t, row.size());
  for (std::size_t i = 0; i < row.size(); ++i) {
    const bool is_text = std::holds_alternative<std::string_view>(row[i]);
    if (is_text != (t.spec.columns[i].type == ColumnType::text)) {
      throw std::invalid_argument("hdrive::log: table '" + t.spec.name + "' column '" +
                                  t.spec.columns[i].name + "' is " +
                                  std::string(sql_type_name(t.spec.columns[i].type)) +
                                  ", the row's value is of another type");
    }
  }
  if (impl_->direct[table.index]) {
    impl_->append_direct(table.index, row_mark(row, t.seq_column), row);
    return;
  }
  impl_->begin_if_needed();
  if (impl_->batches(t)) {
    impl_->insert(table.index, row_mark(row, t.seq_column), row);
    return;
  }
  sqlite3_stmt* stmt = t.insert.get();
  for (std::size_t i = 0; i < row.size(); ++i) {
    const int index = static_cast<int>(i + 1);
    if (const double* d = std::get_if<double>(&row[i])) {
      bind_double(stmt, index, *d);
    } else if (const std::int64_t* n = std::get_if<std::int64_t>(&row[i])) {
      sqlite3_bind_int64(stmt, index, *n);
    } else {
      detail::bind_text(stmt, index, std::get<std::string_view>(row[i]));
    }
  }
  impl_->insert(table.index, row_mark(row, t.seq_column));
}

void LogWriter::record_gap(std::string_view topic, double t, std::int64_t expected_seq,
                           std::int64_t received_seq) {
  impl_->check_open();
  impl_->begin_if_needed();
  impl_->gaps.add_pending({t, expected_seq});
  sqlite3_stmt* stmt = impl_->insert_gap.get();
  detail::bind_text(stmt, 1, topic);
  bind_double(stmt, 2, t);
  sqlite3_bind_int64(stmt, 3, expected_seq);
  sqlite3_bind_int64(stmt, 4, received_seq);
  const int rc = sqlite3_step(stmt);
  sqlite3_reset(stmt);
  if (rc != SQLITE_DONE) {
    if (detail::storage_failure(rc) == StorageFailure::none) --impl_->gaps.counts.pending;
    impl_->fail("recording a gap of '" + std::string(topic) + "'");
  }
}

void LogWriter::flush() {
  impl_->check_open();
  impl_->commit();
}

void LogWriter::close() {
  if (!impl_->db.is_open()) return;
  auto finish = [this] {
    impl_->tables.clear();  // finalize every statement before closing the connection
    impl_->insert_meta = {};
    impl_->insert_gap = {};
    impl_->db.close();
  };
  try {
    impl_->commit();
  } catch (const StorageError&) {
    finish();  // the rolled-back rows are counted lost; the committed ones stay readable
    impl_->abandon_direct();
    impl_->spill.reset();
    throw;
  }
  finish();
  impl_->write_direct();
}

const std::string& LogWriter::path() const noexcept { return impl_->db.path(); }

std::uint64_t LogWriter::rows_written() const noexcept { return impl_->rows; }

TableCounts LogWriter::counts(TableHandle table) const {
  impl_->check_handle(table);
  return impl_->counters[table.index].counts;
}

TableCounts LogWriter::gap_counts() const noexcept { return impl_->gaps.counts; }

RowMark row_mark(std::span<const Value> row, std::optional<std::size_t> seq_column) noexcept {
  RowMark mark{row.empty() ? std::nan("") : number(row[0]), std::nullopt};
  if (seq_column && *seq_column < row.size()) {
    const std::int64_t* n = std::get_if<std::int64_t>(&row[*seq_column]);
    mark.seq = n != nullptr ? std::optional(*n) : integral(number(row[*seq_column]));
  }
  return mark;
}

std::optional<std::size_t> seq_column(const TableSpec& spec) noexcept {
  for (std::size_t i = 0; i < spec.columns.size(); ++i) {
    if (spec.columns[i].name == "seq" && spec.columns[i].type == ColumnType::integer) return i;
  }
  return std::nullopt;
}

std::string_view storage_failure_name(StorageFailure failure) noexcept {
  switch (failure) {
    case StorageFailure::disk_full: return "disk full";
    case StorageFailure::io_error: return "I/O error";
    case StorageFailure::none: break;
  }
  return "";
}

}  // namespace hdrive::log
