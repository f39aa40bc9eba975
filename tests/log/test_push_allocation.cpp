// AsyncLogWriter::push must not allocate: every operator new of this test binary is counted per
// thread, and the producer thread's count must not move while it pushes.
#include <gtest/gtest.h>

#include <string>

#include "hdrive/log/async_log_writer.h"
#include "log_test_util.h"
#include "../support/alloc_counter.h"

namespace hdrive::log {
namespace {

TEST(PushAllocation, CounterSeesAllocations) {  // the probe itself works
  const std::size_t before = hdrive::testing::thread_allocations();
  auto* s = new std::string(100, 'x');
  delete s;
  EXPECT_GT(hdrive::testing::thread_allocations(), before);
}

TEST(PushAllocation, PushAndPushGapDoNotAllocate) {
  test::TempDir dir;
  AsyncLogWriter writer(dir.file("run.db"), {.ring_rows = 1024});
  const TableHandle numbers = writer.add_table(
      {"servo_telemetry", {{"t", ColumnType::real, "s", ""}, {"e_x", ColumnType::real, "m", ""}}});
  const TableHandle events = writer.add_table(
      {"event", {{"t", ColumnType::real, "s", ""}, {"code", ColumnType::integer, "", ""},
                 {"message", ColumnType::text, "", ""}}});
  writer.start();
  const std::string message(200, 'm');  // longer than a ring cell: truncated, still no allocation
  const std::size_t before = hdrive::testing::thread_allocations();
  for (int i = 0; i < 5000; ++i) {  // more than the ring holds: drops must not allocate either
    const double row[] = {i * 1.0, 0.5};
    writer.push(numbers, row);
    const Value event[] = {i * 1.0, std::int64_t{i}, std::string_view(message)};
    writer.push(events, event);
    writer.push_gap(numbers, i * 1.0, i, i + 1);
  }
  EXPECT_EQ(hdrive::testing::thread_allocations(), before);
  writer.stop();
}

}  // namespace
}  // namespace hdrive::log
