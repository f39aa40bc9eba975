// LogWriter -> LogReader round trips, against the rule documented in docs/log-format.md:
// every double comes back bit-identical, except NaN (stored as NULL, read back as NaN) and
// -0.0 (SQLite stores integral REALs compactly, so it reads back as +0.0).
#include "hdrive/log/log_writer.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <array>
#include <bit>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "hdrive/log/log_reader.h"
#include "log_test_util.h"

namespace hdrive::log {
namespace {

using test::expect_throw_mentioning;
using test::TempDir;

/// What the documented rule says a stored double reads back as.
double after_storage(double x) {
  if (std::isnan(x)) return std::numeric_limits<double>::quiet_NaN();
  return x == 0.0 ? 0.0 : x;
}

void expect_same_bits(double expected, double actual, const std::string& where) {
  if (std::isnan(expected)) {
    EXPECT_TRUE(std::isnan(actual)) << where;
  } else {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(expected), std::bit_cast<std::uint64_t>(actual))
        << where << ": " << expected << " vs " << actual;
  }
}

TableSpec numeric_spec() {
  return {"plant_truth",
          {{"t", ColumnType::real, "s", "sample time"},
           {"seq", ColumnType::integer, "", "sequence number"},
           {"r_x", ColumnType::real, "m", "link x"},
           {"r_y", ColumnType::real, "m", "link y"},
           {"theta", ColumnType::real, "rad", "link angle"}}};
}

std::string query_one(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr), SQLITE_OK);
  std::string result;
  if (sqlite3_step(stmt) == SQLITE_ROW) {
    result = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
  }
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return result;
}

// batch_rows and write_once change how rows reach the file, not what the file holds: the same
// random rows (NaN payloads, signed zeros, both append overloads) give the same cells, types
// included, and counts say every row is committed once.
TEST(LogWriter, BatchedInsertsStoreTheSameCells) {
  TempDir dir;
  const WriterOptions variants[] = {{.commit_rows = 97, .batch_rows = 1},
                                    {.commit_rows = 97, .batch_rows = 16},
                                    {.commit_rows = 97, .batch_rows = 16, .write_once = true},
                                    {.commit_rows = 97, .batch_rows = 16, .write_once = true, .direct_pages = true}};
  constexpr std::size_t kVariants = std::size(variants);
  std::string paths[kVariants];
  for (std::size_t v = 0; v < kVariants; ++v) {
    const std::string path = dir.file("variant-" + std::to_string(v) + ".db");
    paths[v] = path;
    std::mt19937_64 rng(7);
    LogWriter writer(path, variants[v]);
    const TableHandle a = writer.add_table(numeric_spec());
    TableSpec other = numeric_spec();
    other.name = "measured_state";
    const TableHandle b = writer.add_table(other);
    for (int r = 0; r < 1001; ++r) {  // 1001 = 62 batches of 16 and 9 rows
      double reals[5];
      for (double& x : reals) x = std::bit_cast<double>(rng());
      if (r == 3) reals[2] = -0.0;
      const Value row[] = {reals[0], static_cast<std::int64_t>(rng()), reals[1], reals[2], reals[3]};
      writer.append(a, row);
      const double doubles[] = {reals[4], static_cast<double>(r), reals[1], reals[2], reals[3]};
      writer.append(b, doubles);
    }
    writer.flush();
    if (variants[v].direct_pages) {  // in the file only from close() on
      EXPECT_EQ(writer.counts(a).pending + writer.counts(b).pending, 2002U);
      writer.close();
    }
    EXPECT_EQ(writer.counts(a).committed, 1001U);
    EXPECT_EQ(writer.counts(b).committed, 1001U);
    EXPECT_EQ(writer.counts(a).pending + writer.counts(b).pending, 0U);
    writer.close();
    EXPECT_EQ(query_one(path, "PRAGMA integrity_check"), "ok") << "variant " << v;
  }
  for (const char* table : {"plant_truth", "measured_state"}) {
    // Storage classes (and values as quote() prints them); the bits are compared below.
    const std::string sql = std::string("SELECT group_concat(typeof(t)||typeof(seq)||typeof(r_x)||typeof(r_y)||typeof(theta)||"
                                        "quote(t)||quote(seq)||quote(r_x)||quote(r_y)||quote(theta), ';') FROM ") + table;
    const std::string one = query_one(paths[0], sql);
    EXPECT_FALSE(one.empty());
    for (std::size_t v = 1; v < kVariants; ++v) EXPECT_EQ(query_one(paths[v], sql), one) << table << " variant " << v;
  }
  for (std::size_t v = 1; v < kVariants; ++v) {
    for (const char* table : {"plant_truth", "measured_state"}) {
      const LogReader ra(paths[0]), rb(paths[v]);
      const TableData da = ra.read(table), db = rb.read(table);
      ASSERT_EQ(da.rows(), 1001U);
      ASSERT_EQ(db.rows(), da.rows());
      for (std::size_t c = 0; c < da.columns.size(); ++c) {
        for (std::size_t r = 0; r < da.rows(); ++r) {
          expect_same_bits(da.columns[c].values[r], db.columns[c].values[r],
                           std::string(table) + " variant " + std::to_string(v) + " row " + std::to_string(r));
        }
      }
    }
  }
}

/// Every cell of table in rowid order as SQLite reads it back: rowid, storage class and value
/// (the int64, or the double's bits), one string per cell.
std::vector<std::string> stored_cells(const std::string& path, const std::string& table) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, ("SELECT rowid, * FROM " + table + " ORDER BY rowid").c_str(), -1, &stmt, nullptr), SQLITE_OK);
  std::vector<std::string> cells;
  while (sqlite3_step(stmt) == SQLITE_ROW) {
    const std::string rowid = std::to_string(sqlite3_column_int64(stmt, 0));
    for (int c = 1; c < sqlite3_column_count(stmt); ++c) {
      const int type = sqlite3_column_type(stmt, c);
      const std::int64_t value = type == SQLITE_FLOAT ? std::bit_cast<std::int64_t>(sqlite3_column_double(stmt, c))
                                                      : sqlite3_column_int64(stmt, c);
      cells.push_back(rowid + ":" + std::to_string(c) + ":" + std::to_string(type) + ":" + std::to_string(value));
    }
  }
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return cells;
}

// direct_pages encodes the records itself: every boundary of SQLite's integer serial types, the
// integral doubles it stores as integers (in REAL and INTEGER columns, from double and int64
// cells), the int64 range's ends, non-finite values and NaN, and enough wide rows for a tree
// of three levels (leaves, interior pages, root). The cells, their types and rowids must be
// those of the INSERT path, and the file must pass SQLite's integrity check.
TEST(LogWriter, DirectPagesStoreWhatInsertsStore) {
  TempDir dir;
  std::vector<double> doubles = {0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 127.0, 128.0, -128.0, -129.0, 32767.0, 32768.0,
                                 -32768.0, -32769.0, 8388607.0, 8388608.0, -8388608.0, -8388609.0, 2147483647.0,
                                 2147483648.0, -2147483648.0, -2147483649.0, 140737488355327.0, 140737488355328.0,
                                 -140737488355328.0, -140737488355329.0, 9007199254740993.0, 0x1p62, -0x1p62, 0x1p63,
                                 -0x1p63, 0x1p64, 1e300, -1e-300, std::numeric_limits<double>::denorm_min(),
                                 std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                                 std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::max()};
  std::vector<std::int64_t> ints;
  for (const double d : doubles) {
    if (std::fabs(d) < 0x1p63) ints.push_back(static_cast<std::int64_t>(d));
  }
  ints.push_back(std::numeric_limits<std::int64_t>::max());
  ints.push_back(std::numeric_limits<std::int64_t>::min());
  ints.push_back((std::int64_t{1} << 53) + 1);
  TableSpec wide{"wide", {{"t", ColumnType::real, "s", "time"}}};
  for (int c = 1; c < static_cast<int>(kMaxColumns); ++c) {
    wide.columns.push_back({"c" + std::to_string(c), c % 3 == 0 ? ColumnType::integer : ColumnType::real, "", ""});
  }
  const WriterOptions variants[] = {{.commit_rows = 97, .batch_rows = 16, .write_once = true},
                                    {.commit_rows = 97, .batch_rows = 16, .write_once = true, .direct_pages = true}};
  std::string paths[2];
  for (std::size_t v = 0; v < 2; ++v) {
    paths[v] = dir.file("variant-" + std::to_string(v) + ".db");
    LogWriter writer(paths[v], variants[v]);
    const TableHandle edges = writer.add_table(numeric_spec());
    const TableHandle many = writer.add_table(wide);
    const TableHandle empty = writer.add_table(TableSpec{"empty", {{"t", ColumnType::real, "s", "time"}}});
    (void)empty;
    for (const double d : doubles) {  // each value in REAL and INTEGER columns, as double and as int64
      const double as_doubles[] = {d, d, d, -d, d};
      writer.append(edges, as_doubles);
    }
    for (const std::int64_t n : ints) {
      const Value as_ints[] = {n, n, n, -n, n};
      writer.append(edges, as_ints);
    }
    std::mt19937_64 rng(11);
    for (int r = 0; r < 12000; ++r) {  // about 13 rows a leaf: some 900 leaves, two interior pages
      std::array<Value, kMaxColumns> row;
      for (std::size_t c = 0; c < kMaxColumns; ++c) {
        const std::uint64_t bits = rng();
        if (c % 3 == 0 && c > 0) {
          row[c] = static_cast<std::int64_t>(bits) >> (bits % 64);
        } else {
          row[c] = std::bit_cast<double>(bits);
        }
      }
      writer.append(many, row);
    }
    writer.set_meta("after", "the rows");
    writer.close();
    EXPECT_EQ(query_one(paths[v], "PRAGMA integrity_check"), "ok") << "variant " << v;
  }
  for (const char* table : {"plant_truth", "wide", "empty"}) {
    const std::vector<std::string> expected = stored_cells(paths[0], table);
    EXPECT_EQ(stored_cells(paths[1], table), expected) << table;
  }
  EXPECT_EQ(query_one(paths[1], "SELECT count(*) FROM wide"), "12000");
  EXPECT_EQ(query_one(paths[1], "SELECT value FROM _meta WHERE key = 'after'"), "the rows");
  // The direct file is not larger than SQLite's own (the same records, packed leaves).
  EXPECT_LE(std::filesystem::file_size(paths[1]), std::filesystem::file_size(paths[0]));
}

TEST(LogWriter, RandomBitPatternsRoundTripUnderTheNanRule) {
  TempDir dir;
  const std::string path = dir.file("run.db");
  std::mt19937_64 rng(20240611);
  std::vector<std::vector<double>> rows;
  std::vector<std::int64_t> seqs;
  {
    LogWriter writer(path, {.commit_rows = 97});
    const TableHandle table = writer.add_table(numeric_spec());
    // Every bit pattern: denormals, infinities, NaNs with payloads, signed zeros, extremes.
    const double specials[] = {0.0, -0.0, std::numeric_limits<double>::infinity(),
                               -std::numeric_limits<double>::infinity(),
                               std::numeric_limits<double>::denorm_min(),
                               std::numeric_limits<double>::max(),
                               std::numeric_limits<double>::lowest(), 1.0, 9007199254740993.0};
    for (int r = 0; r < 2000; ++r) {
      std::vector<double> reals(4);
      for (double& x : reals) x = std::bit_cast<double>(rng());
      if (r < 9) reals[1] = specials[r];
      const auto seq = static_cast<std::int64_t>(rng());
      const Value row[] = {reals[0], seq, reals[1], reals[2], reals[3]};
      writer.append(table, row);
      rows.push_back(reals);
      seqs.push_back(seq);
    }
  }
  const LogReader reader(path);
  const TableData data = reader.read("plant_truth");
  ASSERT_EQ(data.rows(), rows.size());
  ASSERT_EQ(data.columns.size(), 5U);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::string where = "row " + std::to_string(r);
    expect_same_bits(after_storage(rows[r][0]), data.column("t").values[r], where + " t");
    EXPECT_EQ(data.column("seq").values[r], static_cast<double>(seqs[r])) << where;
    expect_same_bits(after_storage(rows[r][1]), data.column("r_x").values[r], where + " r_x");
    expect_same_bits(after_storage(rows[r][2]), data.column("r_y").values[r], where + " r_y");
    expect_same_bits(after_storage(rows[r][3]), data.column("theta").values[r], where);
  }
}

TEST(LogWriter, DoubleRowsAndIntegerColumns) {
  TempDir dir;
  const std::string path = dir.file("run.db");
  {
    LogWriter writer(path);
    const TableHandle table = writer.add_table(numeric_spec());
    for (int i = 0; i < 10; ++i) {
      const double row[] = {0.001 * i, static_cast<double>(i), 0.1 * i, -0.2 * i, 1.0 / (i + 1)};
      writer.append(table, row);
    }
  }
  const TableData data = LogReader(path).read("plant_truth");
  ASSERT_EQ(data.rows(), 10U);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(data.column("t").values[i], 0.001 * i);
    EXPECT_EQ(data.column("seq").values[i], i);
    EXPECT_EQ(data.column("theta").values[i], 1.0 / (i + 1));
  }
  // The integer column really holds SQLite INTEGERs.
  EXPECT_EQ(query_one(path, "SELECT typeof(seq) FROM plant_truth LIMIT 1"), "integer");
}

TEST(LogWriter, TextColumns) {
  TempDir dir;
  const std::string path = dir.file("run.db");
  const std::vector<std::string> messages = {"", "plain", "with \"quotes\", commas\nand newline",
                                             "caf\xc3\xa9 \xce\xb8"};
  {
    LogWriter writer(path);
    const TableHandle table = writer.add_table(
        {"event", {{"t", ColumnType::real, "s", ""}, {"severity", ColumnType::integer, "", ""},
                   {"message", ColumnType::text, "", ""}}});
    for (std::size_t i = 0; i < messages.size(); ++i) {
      const Value row[] = {0.5 * static_cast<double>(i), static_cast<std::int64_t>(i),
                           std::string_view(messages[i])};
      writer.append(table, row);
    }
  }
  const TableData data = LogReader(path).read("event");
  ASSERT_EQ(data.rows(), messages.size());
  EXPECT_EQ(data.column("message").text, messages);
  EXPECT_EQ(data.column("severity").values[3], 3.0);
}

TEST(LogWriter, ColumnsAndMetaAreDocumented) {
  TempDir dir;
  const std::string path = dir.file("run.db");
  {
    LogWriter writer(path);
    writer.add_table(numeric_spec());
    writer.set_meta("config", "servo:\n  rate: 4000\n");
    writer.set_meta("command_line", "first");
    writer.set_meta("command_line", "hdrive_logger --out run.db");
  }
  const LogReader reader(path);
  const std::vector<ColumnSpec> columns = reader.columns("plant_truth");
  const TableSpec spec = numeric_spec();
  ASSERT_EQ(columns.size(), spec.columns.size());
  for (std::size_t i = 0; i < columns.size(); ++i) {
    EXPECT_EQ(columns[i].name, spec.columns[i].name);
    EXPECT_EQ(columns[i].type, spec.columns[i].type);
    EXPECT_EQ(columns[i].unit, spec.columns[i].unit);
    EXPECT_EQ(columns[i].description, spec.columns[i].description);
  }
  EXPECT_EQ(reader.meta("config"), "servo:\n  rate: 4000\n");
  EXPECT_EQ(reader.meta("command_line"), "hdrive_logger --out run.db");
  EXPECT_EQ(reader.meta("software_version"), HDRIVE_VERSION);
  EXPECT_EQ(reader.meta("format"), "hdrive-log 1");
  const std::string start = reader.meta("start_time").value_or("");
  EXPECT_EQ(start.size(), 20U) << start;  // YYYY-MM-DDTHH:MM:SSZ
  EXPECT_EQ(start.back(), 'Z');
  EXPECT_FALSE(reader.meta("no_such_key").has_value());
}

TEST(LogWriter, UsesWalJournal) {
  TempDir dir;
  const std::string path = dir.file("run.db");
  {
    LogWriter writer(path);
    EXPECT_TRUE(std::filesystem::exists(path + "-wal"));
  }
  // Closed: the WAL was folded into the file, which stands alone.
  EXPECT_FALSE(std::filesystem::exists(path + "-wal"));
  EXPECT_EQ(query_one(path, "PRAGMA journal_mode"), "wal");
}

// write_once: no WAL beside the file while it is written, a rollback-journal file afterwards.
TEST(LogWriter, WriteOnceWritesNoWal) {
  TempDir dir;
  const std::string path = dir.file("run.db");
  {
    LogWriter writer(path, {.write_once = true});
    const TableHandle a = writer.add_table(numeric_spec());
    const double row[] = {0.0, 1.0, 2.0, 3.0, 4.0};
    writer.append(a, row);
    writer.flush();
    EXPECT_FALSE(std::filesystem::exists(path + "-wal"));
    EXPECT_FALSE(std::filesystem::exists(path + "-journal"));  // the journal is in memory
  }
  EXPECT_EQ(query_one(path, "PRAGMA journal_mode"), "delete");
  EXPECT_EQ(query_one(path, "SELECT count(*) FROM plant_truth"), "1");
}

TEST(LogWriter, CommitsEveryNRows) {
  TempDir dir;
  const std::string path = dir.file("run.db");
  LogWriter writer(path, {.commit_rows = 10, .commit_interval = std::chrono::hours(1)});
  const TableHandle table = writer.add_table(numeric_spec());
  for (int i = 0; i < 25; ++i) {
    const double row[] = {i * 1.0, 0, 0, 0, 0};
    writer.append(table, row);
  }
  // A concurrent reader (WAL) sees committed batches only.
  EXPECT_EQ(LogReader(path).read("plant_truth").rows(), 20U);
  writer.flush();
  EXPECT_EQ(LogReader(path).read("plant_truth").rows(), 25U);
  writer.close();
  EXPECT_EQ(LogReader(path).read("plant_truth").rows(), 25U);
}

TEST(LogWriter, ZeroCommitIntervalCommitsEveryRow) {
  TempDir dir;
  const std::string path = dir.file("run.db");
  LogWriter writer(path, {.commit_rows = 1000000, .commit_interval = std::chrono::seconds(0)});
  const TableHandle table = writer.add_table(numeric_spec());
  for (int i = 0; i < 3; ++i) {
    const double row[] = {i * 1.0, 0, 0, 0, 0};
    writer.append(table, row);
    EXPECT_EQ(LogReader(path).read("plant_truth").rows(), static_cast<std::size_t>(i + 1));
  }
}

TEST(LogWriter, GapsAreRecorded) {
  TempDir dir;
  const std::string path = dir.file("run.db");
  {
    LogWriter writer(path);
    writer.add_table(numeric_spec());
    writer.record_gap("plant_truth", 1.25, 100, 103);
    writer.record_gap("measured_state", 2.5, 7, 9);
  }
  const std::vector<Gap> gaps = LogReader(path).gaps();
  ASSERT_EQ(gaps.size(), 2U);
  EXPECT_EQ(gaps[0].topic, "plant_truth");
  EXPECT_EQ(gaps[0].t, 1.25);
  EXPECT_EQ(gaps[0].expected_seq, 100);
  EXPECT_EQ(gaps[0].received_seq, 103);
  EXPECT_EQ(gaps[1].topic, "measured_state");
}

TEST(LogWriter, BadPathNamesThePath) {
  const std::string path = "/nonexistent_hdrive_dir/sub/run.db";
  expect_throw_mentioning([&] { LogWriter writer(path); }, path);
}

TEST(LogWriter, RefusesAnExistingFileUnlessOverwrite) {
  TempDir dir;
  const std::string path = dir.file("run.db");
  {
    LogWriter writer(path);
    const TableHandle table = writer.add_table(numeric_spec());
    const double row[] = {1, 2, 3, 4, 5};
    writer.append(table, row);
  }
  expect_throw_mentioning([&] { LogWriter writer(path); }, "already exists");
  { LogWriter writer(path, {.overwrite = true}); }
  EXPECT_EQ(LogReader(path).topics().size(), 0U);
}

TEST(LogWriter, RejectsMismatchedRows) {
  TempDir dir;
  LogWriter writer(dir.file("run.db"));
  const TableHandle numbers = writer.add_table(numeric_spec());
  const TableHandle events = writer.add_table(
      {"event", {{"t", ColumnType::real, "s", ""}, {"message", ColumnType::text, "", ""}}});
  const double short_row[] = {1, 2};
  EXPECT_THROW(writer.append(numbers, short_row), std::invalid_argument);
  const double two[] = {1, 2};
  expect_throw_mentioning([&] { writer.append(events, two); }, "TEXT");
  const Value wrong_kind[] = {1.0, 2.0};
  expect_throw_mentioning([&] { writer.append(events, wrong_kind); }, "message");
  const Value text_in_number[] = {1.0, std::int64_t{1}, std::string_view("x"), 0.0, 0.0};
  expect_throw_mentioning([&] { writer.append(numbers, text_in_number); }, "r_x");
  expect_throw_mentioning([&] { writer.add_table(numeric_spec()); }, "added twice");
  EXPECT_THROW(writer.append(TableHandle{7}, short_row), std::invalid_argument);
}

TEST(LogWriter, ClosedWriterRefusesWork) {
  TempDir dir;
  LogWriter writer(dir.file("run.db"));
  const TableHandle table = writer.add_table(numeric_spec());
  writer.close();
  writer.close();  // idempotent
  const double row[] = {1, 2, 3, 4, 5};
  EXPECT_THROW(writer.append(table, row), std::logic_error);
}

TEST(LogReader, ErrorsNameTheFileAndTopic) {
  TempDir dir;
  const std::string missing = dir.file("missing.db");
  expect_throw_mentioning([&] { LogReader reader(missing); }, missing);

  const std::string garbage = dir.file("garbage.db");
  std::ofstream(garbage) << "this is not a database, just some text that is long enough......";
  expect_throw_mentioning([&] { LogReader reader(garbage); }, garbage);

  const std::string foreign = dir.file("foreign.db");
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(foreign.c_str(), &db), SQLITE_OK);
  sqlite3_exec(db, "CREATE TABLE x(a)", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  expect_throw_mentioning([&] { LogReader reader(foreign); }, "not an hdrive log");

  const std::string path = dir.file("run.db");
  { LogWriter writer(path); writer.add_table(numeric_spec()); }
  const LogReader reader(path);
  expect_throw_mentioning([&] { reader.read("no_such_topic"); }, "no_such_topic");
  expect_throw_mentioning([&] { reader.columns("no_such_topic"); }, path);
  expect_throw_mentioning([&] { reader.read("plant_truth").column("zz"); }, "zz");
}

TEST(LogReader, TopicsInCreationOrderWithoutInternalTables) {
  TempDir dir;
  const std::string path = dir.file("run.db");
  {
    LogWriter writer(path);
    for (const char* name : {"servo_telemetry", "plant_truth", "event"}) {
      writer.add_table({name, {{"t", ColumnType::real, "s", ""}}});
    }
  }
  EXPECT_EQ(LogReader(path).topics(),
            (std::vector<std::string>{"servo_telemetry", "plant_truth", "event"}));
}


// A read of some columns gives those columns of the full read, in the order named, bit for bit.
TEST(LogReader, ReadsTheNamedColumnsAsTheFullReadHasThem) {
  TempDir dir;
  const std::string path = dir.file("run.db");
  {
    LogWriter writer(path);
    const TableHandle a = writer.add_table(numeric_spec());
    std::mt19937_64 rng(11);
    for (int r = 0; r < 300; ++r) {
      const Value row[] = {std::bit_cast<double>(rng()), static_cast<std::int64_t>(r), std::bit_cast<double>(rng()),
                           std::nan(""), std::bit_cast<double>(rng())};
      writer.append(a, row);
    }
  }
  const LogReader reader(path);
  const TableData all = reader.read("plant_truth");
  constexpr std::string_view names[] = {"theta", "t", "r_y"};
  const TableData some = reader.read("plant_truth", names);
  ASSERT_EQ(some.columns.size(), 3U);
  ASSERT_EQ(some.rows(), 300U);
  for (std::size_t c = 0; c < 3; ++c) {
    EXPECT_EQ(some.columns[c].spec.name, names[c]);
    const auto& full = all.column(names[c]).values;
    for (std::size_t r = 0; r < full.size(); ++r) expect_same_bits(full[r], some.columns[c].values[r], std::string(names[c]));
  }
  constexpr std::string_view unknown[] = {"t", "omega"};
  expect_throw_mentioning([&] { (void)reader.read("plant_truth", unknown); }, "omega");
}

}  // namespace
}  // namespace hdrive::log

namespace hdrive::log {
namespace {

TEST(LogWriter, CodeTablesNameTheirCodes) {
  TempDir dir;
  const std::string path = dir.file("run.db");
  {
    LogWriter writer(path);
    const LogWriter::Code codes[] = {{501, "measured_missing", "servo: no sample"}, {701, "log_storage_failed", "disk full"}};
    writer.add_codes("_event_codes", codes);
    EXPECT_THROW(writer.add_codes("_event_codes", codes), std::runtime_error) << "a second table of that name";
  }
  EXPECT_EQ(query_one(path, "SELECT name FROM _event_codes WHERE code = 701"), "log_storage_failed");
  EXPECT_EQ(query_one(path, "SELECT count(*) || ' ' || group_concat(meaning, '|') FROM _event_codes"),
            "2 servo: no sample|disk full");
  EXPECT_TRUE(LogReader(path).topics().empty()) << "an internal table, not a topic";
}

}  // namespace
}  // namespace hdrive::log
