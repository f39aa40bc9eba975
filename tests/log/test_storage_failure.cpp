// The log on a failing disk without root: an SQLite VFS shim (made the default for the test)
// whose writes fail with SQLITE_FULL or SQLITE_IOERR_WRITE on demand. tests/log/disk_full.sh
// does the same on a real full tmpfs.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "hdrive/log/async_log_writer.h"
#include "hdrive/log/log_reader.h"
#include "log_test_util.h"

namespace hdrive::log {
namespace {

using test::TempDir;

// --- the shim: every method forwards to the real file; xWrite fails while told to ----------------
struct ShimFile {
  sqlite3_file base;
  sqlite3_file* real;
};

std::atomic<int> g_fail_code{SQLITE_FULL};
std::atomic<int> g_failures_left{0};  // writes still to fail; -1: every write
sqlite3_vfs* g_real_vfs = nullptr;
sqlite3_vfs g_shim_vfs;
sqlite3_io_methods g_shim_methods;

sqlite3_file* real_file(sqlite3_file* f) { return reinterpret_cast<ShimFile*>(f)->real; }

template <typename T>
struct Forward;
template <typename R, typename... A>
struct Forward<R (*)(sqlite3_file*, A...)> {
  template <R (*sqlite3_io_methods::*M)(sqlite3_file*, A...)>
  static R call(sqlite3_file* f, A... a) {
    sqlite3_file* r = real_file(f);
    return (r->pMethods->*M)(r, a...);
  }
};
#define HDRIVE_FORWARD(m) &Forward<decltype(sqlite3_io_methods::m)>::call<&sqlite3_io_methods::m>

int shim_write(sqlite3_file* f, const void* data, int amount, sqlite3_int64 offset) {
  int left = g_failures_left.load();
  while (left != 0) {
    if (left < 0 || g_failures_left.compare_exchange_weak(left, left - 1)) return g_fail_code.load();
  }
  sqlite3_file* r = real_file(f);
  return r->pMethods->xWrite(r, data, amount, offset);
}

int shim_open(sqlite3_vfs*, sqlite3_filename name, sqlite3_file* file, int flags, int* out_flags) {
  auto* shim = reinterpret_cast<ShimFile*>(file);
  shim->real = reinterpret_cast<sqlite3_file*>(shim + 1);
  const int rc = g_real_vfs->xOpen(g_real_vfs, name, shim->real, flags, out_flags);
  shim->base.pMethods = shim->real->pMethods != nullptr ? &g_shim_methods : nullptr;
  return rc;
}

/// Makes the shim the default VFS for one test (LogWriter and LogReader open with the default).
class FailingDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    g_real_vfs = sqlite3_vfs_find(nullptr);
    ASSERT_NE(g_real_vfs, nullptr);
    g_shim_vfs = *g_real_vfs;
    g_shim_vfs.zName = "hdrive_failing_disk";
    g_shim_vfs.szOsFile = static_cast<int>(sizeof(ShimFile)) + g_real_vfs->szOsFile;
    g_shim_vfs.xOpen = shim_open;
    g_shim_vfs.pNext = nullptr;
    g_shim_methods = {3,
                      HDRIVE_FORWARD(xClose),
                      HDRIVE_FORWARD(xRead),
                      shim_write,
                      HDRIVE_FORWARD(xTruncate),
                      HDRIVE_FORWARD(xSync),
                      HDRIVE_FORWARD(xFileSize),
                      HDRIVE_FORWARD(xLock),
                      HDRIVE_FORWARD(xUnlock),
                      HDRIVE_FORWARD(xCheckReservedLock),
                      HDRIVE_FORWARD(xFileControl),
                      HDRIVE_FORWARD(xSectorSize),
                      HDRIVE_FORWARD(xDeviceCharacteristics),
                      HDRIVE_FORWARD(xShmMap),
                      HDRIVE_FORWARD(xShmLock),
                      HDRIVE_FORWARD(xShmBarrier),
                      HDRIVE_FORWARD(xShmUnmap),
                      HDRIVE_FORWARD(xFetch),
                      HDRIVE_FORWARD(xUnfetch)};
    g_failures_left = 0;
    g_fail_code = SQLITE_FULL;
    ASSERT_EQ(sqlite3_vfs_register(&g_shim_vfs, 1), SQLITE_OK);
  }
  void TearDown() override {
    g_failures_left = 0;
    sqlite3_vfs_register(g_real_vfs, 1);
    sqlite3_vfs_unregister(&g_shim_vfs);
  }
};

TableSpec telemetry() {
  return {"servo_telemetry", {{"t", ColumnType::real, "s", ""}, {"seq", ColumnType::integer, "", ""},
                              {"e_x", ColumnType::real, "m", ""}}};
}

void expect_rows_zero_to(const std::string& path, std::size_t n) {
  const TableData data = LogReader(path).read("servo_telemetry");
  ASSERT_EQ(data.rows(), n);
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(data.column("seq").values[i], static_cast<double>(i));
}

/// Pushes rows seq [from, to) and waits until the writer has taken them all.
void push_rows(AsyncLogWriter& writer, TableHandle table, int from, int to) {
  for (int i = from; i < to; ++i) {
    const double row[] = {i * 0.001, static_cast<double>(i), 0.0};
    ASSERT_EQ(writer.push(table, row), PushStatus::ok) << i;
  }
  while (writer.fullest_ring() > 0.0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

TEST_F(FailingDisk, LogWriterRollsBackTheOpenBatchAndCountsItLost) {
  TempDir dir;
  const std::string path = dir.file("run.db");
  LogWriter writer(path, {.commit_rows = 10});
  const TableHandle table = writer.add_table(telemetry());
  for (int i = 0; i < 25; ++i) {  // 20 committed, 5 pending
    const double row[] = {i * 0.001, static_cast<double>(i), 0.0};
    writer.append(table, row);
  }
  g_failures_left = -1;
  try {
    for (int i = 25; i < 30; ++i) {  // the 10th row of the batch commits, and the commit fails
      const double row[] = {i * 0.001, static_cast<double>(i), 0.0};
      writer.append(table, row);
    }
    ADD_FAILURE() << "no StorageError";
  } catch (const StorageError& e) {
    EXPECT_EQ(e.kind(), StorageFailure::disk_full);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  const TableCounts counts = writer.counts(table);
  EXPECT_EQ(counts.committed, 20U);
  EXPECT_EQ(counts.pending, 0U);
  EXPECT_EQ(counts.lost, 10U);
  ASSERT_TRUE(counts.first_lost && counts.first_lost->seq);
  EXPECT_EQ(*counts.first_lost->seq, 20);
  EXPECT_DOUBLE_EQ(counts.first_lost->t, 0.020);
  EXPECT_NO_THROW(writer.close());  // nothing left to commit; the WAL stays beside the file
  expect_rows_zero_to(path, 20);
}

TEST_F(FailingDisk, DiskFullKeepsEveryCommittedRowAndCountsEveryOtherOne) {
  TempDir dir;
  const std::string path = dir.file("run.db");
  AsyncLogWriter writer(path, {.writer = {.commit_rows = 100}, .ring_rows = 4096});
  const TableHandle table = writer.add_table(telemetry());
  writer.start();
  push_rows(writer, table, 0, 1000);  // ten full batches
  while (writer.committed(table) < 1000) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  g_failures_left = -1;  // the disk stays full
  push_rows(writer, table, 1000, 1550);
  writer.stop();
  EXPECT_EQ(writer.failure(), StorageFailure::disk_full);
  EXPECT_EQ(writer.committed(table), 1000U);
  EXPECT_EQ(writer.lost(table), 550U);
  EXPECT_EQ(writer.lost(), 550U);
  EXPECT_EQ(writer.dropped(), 0U);
  EXPECT_FALSE(writer.loss_recorded());
  EXPECT_NE(writer.failure_message().find(path), std::string::npos) << writer.failure_message();
  const std::string loss = writer.loss_json();
  EXPECT_NE(loss.find("\"cause\": \"disk full\""), std::string::npos) << loss;
  EXPECT_NE(loss.find("\"servo_telemetry\": {\"committed\": 1000, \"lost\": 550, \"first_lost_seq\": 1000, "
                      "\"first_lost_t\": 1}"),
            std::string::npos)
      << loss;
  EXPECT_NE(loss.find("\"rows_lost\": 550"), std::string::npos) << loss;
  expect_rows_zero_to(path, 1000);  // from the main file and the WAL left beside it, disk still full
}

TEST_F(FailingDisk, TheLossIsRecordedWhenTheFileTakesOneMoreRowButRowsAreNotResumed) {
  TempDir dir;
  const std::string path = dir.file("run.db");
  AsyncLogWriter writer(path, {.writer = {.commit_rows = 100}, .ring_rows = 4096});
  const TableHandle table = writer.add_table(telemetry());
  writer.start();
  push_rows(writer, table, 0, 300);
  while (writer.committed(table) < 300) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  g_failures_left = 1;  // one failed write, then space again
  push_rows(writer, table, 300, 450);
  writer.stop();
  EXPECT_EQ(writer.failure(), StorageFailure::disk_full);
  EXPECT_EQ(writer.committed(table), 300U);
  EXPECT_EQ(writer.lost(table), 150U);
  ASSERT_TRUE(writer.loss_recorded());
  expect_rows_zero_to(path, 300);
  const LogReader reader(path);
  EXPECT_EQ(reader.meta("storage_loss"), writer.loss_json());
}

TEST_F(FailingDisk, AnIoErrorIsReportedAsSuch) {
  TempDir dir;
  const std::string path = dir.file("run.db");
  AsyncLogWriter writer(path, {.writer = {.commit_rows = 10}, .ring_rows = 256});
  const TableHandle table = writer.add_table(telemetry());
  writer.start();
  g_fail_code = SQLITE_IOERR_WRITE;
  g_failures_left = -1;
  push_rows(writer, table, 0, 50);
  EXPECT_FALSE(writer.set_meta("key", "value"));
  writer.stop();
  EXPECT_EQ(writer.failure(), StorageFailure::io_error);
  EXPECT_EQ(writer.committed(table), 0U);
  EXPECT_EQ(writer.lost(table), 50U);
  EXPECT_EQ(storage_failure_name(writer.failure()), "I/O error");
}

}  // namespace
}  // namespace hdrive::log
