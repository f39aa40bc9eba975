#include "hdrive/log/row_ring.h"

#include <gtest/gtest.h>

#include <string>
#include <thread>

namespace hdrive::log {
namespace {

constexpr ColumnType kTypes[] = {ColumnType::real, ColumnType::integer, ColumnType::text};

TEST(RowRing, CapacityIsAPowerOfTwo) {
  EXPECT_EQ(RowRing(kTypes, 0).capacity(), 2U);
  EXPECT_EQ(RowRing(kTypes, 5).capacity(), 8U);
  EXPECT_EQ(RowRing(kTypes, 1024).capacity(), 1024U);
  EXPECT_THROW(RowRing(std::span<const ColumnType>{}, 4), std::invalid_argument);
}

TEST(RowRing, KeepsOrderKindsAndTextAcrossWrapAround) {
  RowRing ring(kTypes, 4);
  std::array<Value, kMaxColumns> out;
  EXPECT_TRUE(ring.front(out).empty());
  for (int i = 0; i < 50; ++i) {  // wraps the 4-row ring many times
    const std::string text = "message " + std::to_string(i);
    // Alternate the kind of the REAL column's value: an int64 must come back as an int64.
    const Value row[] = {i % 2 ? Value{0.5 * i} : Value{std::int64_t{i}}, std::int64_t{-i},
                         std::string_view(text)};
    ASSERT_EQ(ring.push(row), PushStatus::ok);
    const std::span<const Value> got = ring.front(out);
    ASSERT_EQ(got.size(), 3U);
    if (i % 2) {
      EXPECT_EQ(std::get<double>(got[0]), 0.5 * i);
    } else {
      EXPECT_EQ(std::get<std::int64_t>(got[0]), i);
    }
    EXPECT_EQ(std::get<std::int64_t>(got[1]), -i);
    EXPECT_EQ(std::get<std::string_view>(got[2]), text);
    ring.pop();
  }
  EXPECT_EQ(ring.dropped(), 0U);
}

TEST(RowRing, FullRingDropsAndCounts) {
  constexpr ColumnType types[] = {ColumnType::real, ColumnType::real};
  RowRing ring(types, 8);
  for (int i = 0; i < 20; ++i) {
    const double row[] = {1.0 * i, 2.0 * i};
    EXPECT_EQ(ring.push(row), i < 8 ? PushStatus::ok : PushStatus::dropped) << i;
  }
  EXPECT_EQ(ring.dropped(), 12U);
  std::array<Value, kMaxColumns> out;
  for (int i = 0; i < 8; ++i) {  // the oldest rows were kept
    ASSERT_EQ(std::get<double>(ring.front(out)[0]), 1.0 * i);
    ring.pop();
  }
  EXPECT_TRUE(ring.front(out).empty());
}

TEST(RowRing, RejectsMismatchedRows) {
  RowRing ring(kTypes, 8);
  const double doubles[] = {1, 2, 3};
  EXPECT_EQ(ring.push(doubles), PushStatus::bad_row);  // TEXT column
  const Value short_row[] = {1.0, std::int64_t{2}};
  EXPECT_EQ(ring.push(short_row), PushStatus::bad_row);
  const Value text_in_real[] = {std::string_view("x"), std::int64_t{2}, std::string_view("y")};
  EXPECT_EQ(ring.push(text_in_real), PushStatus::bad_row);
  const Value number_in_text[] = {1.0, std::int64_t{2}, 3.0};
  EXPECT_EQ(ring.push(number_in_text), PushStatus::bad_row);
  EXPECT_EQ(ring.dropped(), 0U);
}

TEST(RowRing, LongTextIsCutAtACharacterBoundary) {
  RowRing ring(kTypes, 2);
  std::array<Value, kMaxColumns> out;
  const std::string ascii(300, 'a');
  const Value row[] = {0.0, std::int64_t{0}, std::string_view(ascii)};
  ASSERT_EQ(ring.push(row), PushStatus::ok);
  EXPECT_EQ(std::get<std::string_view>(ring.front(out)[2]), ascii.substr(0, kMaxTextBytes));
  ring.pop();
  // 126 ASCII bytes then a 2-byte character straddling byte 127: the character is dropped whole.
  const std::string straddling = std::string(126, 'b') + "\xce\xb8" + "tail";
  const Value row2[] = {0.0, std::int64_t{0}, std::string_view(straddling)};
  ASSERT_EQ(ring.push(row2), PushStatus::ok);
  EXPECT_EQ(std::get<std::string_view>(ring.front(out)[2]), std::string(126, 'b'));
}

TEST(RowRing, ProducerAndConsumerThreadsLoseNothing) {
  constexpr ColumnType types[] = {ColumnType::real, ColumnType::integer};
  RowRing ring(types, 64);  // small: the producer retries on full, exercising the hand-off
  constexpr std::int64_t kRows = 200000;
  std::thread producer([&] {
    for (std::int64_t i = 0; i < kRows;) {
      const Value row[] = {0.5 * static_cast<double>(i), i};
      if (ring.push(row) == PushStatus::ok) ++i;
    }
  });
  std::array<Value, kMaxColumns> out;
  for (std::int64_t expected = 0; expected < kRows;) {
    const std::span<const Value> row = ring.front(out);
    if (row.empty()) continue;
    ASSERT_EQ(std::get<std::int64_t>(row[1]), expected);
    ASSERT_EQ(std::get<double>(row[0]), 0.5 * static_cast<double>(expected));
    ring.pop();
    ++expected;
  }
  producer.join();
}

}  // namespace
}  // namespace hdrive::log
