#include "hdrive/log/row_ring.h"

#include <bit>
#include <cstring>
#include <stdexcept>
#include <string_view>

namespace hdrive::log {

namespace {

constexpr std::size_t kTextWords = (kMaxTextBytes + 1 + 7) / 8;  // length byte + text

/// The longest prefix of text of at most kMaxTextBytes bytes that does not split a UTF-8
/// character.
std::size_t text_length(std::string_view text) noexcept {
  if (text.size() <= kMaxTextBytes) return text.size();
  std::size_t n = kMaxTextBytes;
  while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0U) == 0x80U) --n;
  return n;
}

}  // namespace

RowRing::RowRing(std::span<const ColumnType> types, std::size_t capacity)
    : types_(types.begin(), types.end()), text_word_(types.size(), 0) {
  if (types.empty() || types.size() > kMaxColumns) {
    throw std::invalid_argument("hdrive::log: a ring row needs 1.." + std::to_string(kMaxColumns) +
                                " columns, not " + std::to_string(types.size()));
  }
  stride_ = 1 + types.size();
  for (std::size_t i = 0; i < types.size(); ++i) {
    if (types[i] == ColumnType::text) {
      text_word_[i] = stride_;
      stride_ += kTextWords;
    }
  }
  const std::size_t rows = std::bit_ceil(capacity < 2 ? std::size_t{2} : capacity);
  mask_ = rows - 1;
  storage_ = std::make_unique<std::uint64_t[]>(rows * stride_);
}

bool RowRing::reserve(std::size_t& index) noexcept {
  index = tail_.load(std::memory_order_relaxed);
  if (index - head_.load(std::memory_order_acquire) > mask_) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  return true;
}

void RowRing::publish(std::size_t index) noexcept {
  tail_.store(index + 1, std::memory_order_release);
}

PushStatus RowRing::push(std::span<const Value> row) noexcept {
  if (row.size() != types_.size()) return PushStatus::bad_row;
  for (std::size_t i = 0; i < row.size(); ++i) {
    if (std::holds_alternative<std::string_view>(row[i]) != (types_[i] == ColumnType::text)) {
      return PushStatus::bad_row;
    }
  }
  std::size_t index = 0;
  if (!reserve(index)) return PushStatus::dropped;
  std::uint64_t* words = slot(index);
  std::uint64_t integer_bits = 0;
  for (std::size_t i = 0; i < row.size(); ++i) {
    std::uint64_t& cell = words[1 + i];
    if (const double* d = std::get_if<double>(&row[i])) {
      cell = std::bit_cast<std::uint64_t>(*d);
    } else if (const std::int64_t* n = std::get_if<std::int64_t>(&row[i])) {
      cell = static_cast<std::uint64_t>(*n);
      integer_bits |= std::uint64_t{1} << i;
    } else {
      const std::string_view text = std::get<std::string_view>(row[i]);
      cell = text_length(text);
      std::memcpy(words + text_word_[i], text.data(), cell);
    }
  }
  words[0] = integer_bits;
  publish(index);
  return PushStatus::ok;
}

PushStatus RowRing::push(std::span<const double> row) noexcept {
  if (row.size() != types_.size()) return PushStatus::bad_row;
  for (const ColumnType type : types_) {
    if (type == ColumnType::text) return PushStatus::bad_row;
  }
  std::size_t index = 0;
  if (!reserve(index)) return PushStatus::dropped;
  std::uint64_t* words = slot(index);
  words[0] = 0;
  std::memcpy(words + 1, row.data(), row.size() * sizeof(double));
  publish(index);
  return PushStatus::ok;
}

std::span<const Value> RowRing::front(std::array<Value, kMaxColumns>& out) const noexcept {
  const std::size_t index = head_.load(std::memory_order_relaxed);
  if (index == tail_.load(std::memory_order_acquire)) return {};
  const std::uint64_t* words = slot(index);
  for (std::size_t i = 0; i < types_.size(); ++i) {
    const std::uint64_t cell = words[1 + i];
    if (types_[i] == ColumnType::text) {
      out[i] = std::string_view(reinterpret_cast<const char*>(words + text_word_[i]), cell);
    } else if ((words[0] >> i) & 1U) {
      out[i] = static_cast<std::int64_t>(cell);
    } else {
      out[i] = std::bit_cast<double>(cell);
    }
  }
  return {out.data(), types_.size()};
}

void RowRing::pop() noexcept {
  head_.store(head_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
}

}  // namespace hdrive::log
