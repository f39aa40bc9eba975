#include "hdrive/log/async_log_writer.h"

#include <gtest/gtest.h>

#include <csignal>
#include <thread>

#include "hdrive/log/log_reader.h"
#include "hdrive/runtime/stop_signal.h"
#include "log_test_util.h"

namespace hdrive::log {
namespace {

using test::TempDir;

TableSpec telemetry(const std::string& name) {
  return {name, {{"t", ColumnType::real, "s", ""}, {"seq", ColumnType::integer, "", ""},
                 {"e_x", ColumnType::real, "m", ""}, {"i_x", ColumnType::real, "A", ""}}};
}

TEST(AsyncLogWriter, TwoHundredThousandRowsArriveInOrder) {
  TempDir dir;
  const std::string path = dir.file("run.db");
  constexpr int kRows = 200000;
  {
    AsyncLogWriter writer(path, {.ring_rows = 1U << 18});
    const TableHandle table = writer.add_table(telemetry("servo_telemetry"));
    writer.start();
    std::thread producer([&] {
      for (int i = 0; i < kRows; ++i) {
        const double row[] = {i * 2.5e-4, static_cast<double>(i), 1e-6 * i, -0.001 * i};
        ASSERT_EQ(writer.push(table, row), PushStatus::ok) << i;
      }
    });
    producer.join();
    writer.stop();
    EXPECT_EQ(writer.dropped(), 0U);
    EXPECT_EQ(writer.rows_written(), static_cast<std::uint64_t>(kRows));
  }
  const TableData data = LogReader(path).read("servo_telemetry");
  ASSERT_EQ(data.rows(), static_cast<std::size_t>(kRows));
  for (int i = 0; i < kRows; ++i) {
    ASSERT_EQ(data.column("seq").values[i], i);
    ASSERT_EQ(data.column("t").values[i], i * 2.5e-4);
    ASSERT_EQ(data.column("i_x").values[i], -0.001 * i);
  }
}

TEST(AsyncLogWriter, OneProducerPerTable) {
  TempDir dir;
  const std::string path = dir.file("run.db");
  constexpr int kRows = 20000;
  {
    AsyncLogWriter writer(path, {.ring_rows = 1U << 15});
    const TableHandle a = writer.add_table(telemetry("servo_telemetry"));
    const TableHandle b = writer.add_table(telemetry("plant_truth"));
    writer.start();
    auto produce = [&](TableHandle table, double sign) {
      for (int i = 0; i < kRows; ++i) {
        const double row[] = {i * 1.0, static_cast<double>(i), sign * i, 0.0};
        ASSERT_EQ(writer.push(table, row), PushStatus::ok);
      }
    };
    std::thread pa(produce, a, 1.0);
    std::thread pb(produce, b, -1.0);
    pa.join();
    pb.join();
  }  // the destructor stops, drains and closes
  const LogReader reader(path);
  for (const auto& [topic, sign] : {std::pair{"servo_telemetry", 1.0}, {"plant_truth", -1.0}}) {
    const TableData data = reader.read(topic);
    ASSERT_EQ(data.rows(), static_cast<std::size_t>(kRows));
    for (int i = 0; i < kRows; ++i) ASSERT_EQ(data.column("e_x").values[i], sign * i);
  }
}

TEST(AsyncLogWriter, FullRingDropsNeverBlocksAndStopDrains) {
  TempDir dir;
  const std::string path = dir.file("run.db");
  AsyncLogWriter writer(path, {.ring_rows = 16});
  const TableHandle table = writer.add_table(telemetry("servo_telemetry"));
  // Not started: nothing drains, so the 17th push onwards must drop instead of blocking.
  int accepted = 0;
  for (int i = 0; i < 100; ++i) {
    const double row[] = {i * 1.0, static_cast<double>(i), 0.0, 0.0};
    accepted += writer.push(table, row) == PushStatus::ok;
  }
  EXPECT_EQ(accepted, 16);
  EXPECT_EQ(writer.dropped(table), 84U);
  EXPECT_EQ(writer.dropped(), 84U);
  writer.stop();
  const TableData data = LogReader(path).read("servo_telemetry");
  ASSERT_EQ(data.rows(), 16U);
  for (int i = 0; i < 16; ++i) EXPECT_EQ(data.column("seq").values[i], i);
}

TEST(AsyncLogWriter, FullestRingIsTheFillOfTheFullestTable) {
  TempDir dir;
  AsyncLogWriter writer(dir.file("run.db"), {.ring_rows = 16});
  const TableHandle a = writer.add_table(telemetry("servo_telemetry"));
  const TableHandle b = writer.add_table(telemetry("supervisor_telemetry"));
  EXPECT_EQ(writer.fullest_ring(), 0.0);
  const double row[] = {0.0, 0.0, 0.0, 0.0};
  for (int i = 0; i < 4; ++i) (void)writer.push(a, row);
  for (int i = 0; i < 12; ++i) (void)writer.push(b, row);
  EXPECT_DOUBLE_EQ(writer.fullest_ring(), 12.0 / 16.0);  // not started: nothing drained
  writer.start();
  for (int i = 0; i < 200 && writer.fullest_ring() > 0.0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(writer.fullest_ring(), 0.0);
  writer.stop();
}

TEST(AsyncLogWriter, TextRowsGapsAndMeta) {
  TempDir dir;
  const std::string path = dir.file("run.db");
  {
    AsyncLogWriter writer(path);
    const TableHandle events = writer.add_table(
        {"event", {{"t", ColumnType::real, "s", ""}, {"severity", ColumnType::integer, "", ""},
                   {"message", ColumnType::text, "", ""}}});
    const TableHandle truth = writer.add_table(telemetry("plant_truth"));
    writer.set_meta("config", "rate: 4000");
    writer.start();
    for (int i = 0; i < 100; ++i) {
      const std::string message = "event " + std::to_string(i);
      const Value row[] = {0.01 * i, std::int64_t{i % 4}, std::string_view(message)};
      ASSERT_EQ(writer.push(events, row), PushStatus::ok);
    }
    ASSERT_EQ(writer.push_gap(truth, 0.5, 10, 12), PushStatus::ok);
    const double text_table_row[] = {0, 0, 0};
    EXPECT_EQ(writer.push(events, text_table_row), PushStatus::bad_row);
    EXPECT_EQ(writer.push(TableHandle{9}, text_table_row), PushStatus::bad_row);
    EXPECT_THROW(writer.add_table(telemetry("late")), std::logic_error);
    writer.set_meta("end", "clean");
  }
  const LogReader reader(path);
  const TableData data = reader.read("event");
  ASSERT_EQ(data.rows(), 100U);
  EXPECT_EQ(data.column("message").text[42], "event 42");
  EXPECT_EQ(data.column("severity").values[42], 2.0);
  ASSERT_EQ(reader.gaps().size(), 1U);
  EXPECT_EQ(reader.gaps()[0].topic, "plant_truth");
  EXPECT_EQ(reader.gaps()[0].expected_seq, 10);
  EXPECT_EQ(reader.gaps()[0].received_seq, 12);
  EXPECT_EQ(reader.meta("config"), "rate: 4000");
  EXPECT_EQ(reader.meta("end"), "clean");
}

TEST(AsyncLogWriter, BadPathNamesThePath) {
  const std::string path = "/nonexistent_hdrive_dir/run.db";
  test::expect_throw_mentioning([&] { AsyncLogWriter writer(path); }, path);
}

TEST(StopSignal, SigtermSetsTheFlagAndTheMainThreadFinishesTheLog) {
  TempDir dir;
  const std::string path = dir.file("run.db");
  runtime::clear_stop_request();
  runtime::install_stop_handlers();
  AsyncLogWriter writer(path);
  const TableHandle table = writer.add_table(telemetry("servo_telemetry"));
  writer.start();
  int pushed = 0;
  while (!runtime::stop_requested()) {  // the service's main loop
    const double row[] = {pushed * 1.0, static_cast<double>(pushed), 0.0, 0.0};
    ASSERT_EQ(writer.push(table, row), PushStatus::ok);
    if (++pushed == 1000) std::raise(SIGTERM);
  }
  writer.stop();
  EXPECT_EQ(LogReader(path).read("servo_telemetry").rows(), 1000U);
  std::raise(SIGINT);
  EXPECT_TRUE(runtime::stop_requested());
  runtime::clear_stop_request();
  EXPECT_FALSE(runtime::stop_requested());
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

}  // namespace
}  // namespace hdrive::log
