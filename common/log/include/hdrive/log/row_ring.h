// RowRing: a preallocated lock-free single-producer single-consumer ring of fixed-shape table
// rows, the hand-off between a real-time producer and the log's background writer thread.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "hdrive/log/table_spec.h"
#include "hdrive/log/value.h"

namespace hdrive::log {

/// Longest TEXT cell a ring row holds [bytes]; longer text is cut at a UTF-8 character boundary.
/// Matches the IDL's longest string, string<127>.
inline constexpr std::size_t kMaxTextBytes = 127;

/// Result of a push: ok, dropped because the ring was full (counted, never blocks) or rejected
/// because the row does not match the table (wrong size, TEXT value for a numeric column...).
enum class PushStatus { ok, dropped, bad_row };

/// Rows of one table. push() is called from exactly one producer thread, front()/pop() from
/// exactly one consumer thread. push, front and pop never allocate, lock, block or throw.
class RowRing {
 public:
  /// Allocates room for capacity rows (rounded up to a power of two, at least 2) of a table
  /// with these column types. Throws std::invalid_argument for more than kMaxColumns columns.
  RowRing(std::span<const ColumnType> types, std::size_t capacity);

  /// Producer: copies row into the ring. A TEXT column needs a string_view value; a REAL or
  /// INTEGER column takes a double or an int64 (the kind is kept, as LogWriter::append stores it).
  PushStatus push(std::span<const Value> row) noexcept;
  /// Producer: copies a row of doubles (every column REAL or INTEGER).
  PushStatus push(std::span<const double> row) noexcept;

  /// Consumer: decodes the oldest row into out (text cells point into the ring, valid until
  /// pop()) and returns its cells, or an empty span if the ring is empty.
  std::span<const Value> front(std::array<Value, kMaxColumns>& out) const noexcept;
  /// Consumer: releases the row front() returned.
  void pop() noexcept;

  std::size_t capacity() const noexcept { return mask_ + 1; }
  /// Rows waiting to be popped (a snapshot, readable from any thread).
  std::size_t size() const noexcept {
    return tail_.load(std::memory_order_acquire) - head_.load(std::memory_order_acquire);
  }
  std::size_t columns() const noexcept { return types_.size(); }
  /// Rows refused because the ring was full (producer-side count, readable from any thread).
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }

 private:
  /// Slot layout in 64-bit words: [kind bits][one cell per column][kMaxTextBytes+1 per TEXT].
  std::uint64_t* slot(std::size_t index) const noexcept { return storage_.get() + (index & mask_) * stride_; }
  bool reserve(std::size_t& index) noexcept;
  void publish(std::size_t index) noexcept;

  std::vector<ColumnType> types_;
  std::vector<std::size_t> text_word_;  // per column: first word of its text area (0: none)
  std::size_t stride_ = 0;
  std::size_t mask_ = 0;
  std::unique_ptr<std::uint64_t[]> storage_;
  alignas(64) std::atomic<std::size_t> head_{0};  // next row to pop (consumer-owned)
  alignas(64) std::atomic<std::size_t> tail_{0};  // next row to push (producer-owned)
  alignas(64) std::atomic<std::uint64_t> dropped_{0};
};

static_assert(std::atomic<std::size_t>::is_always_lock_free);
static_assert(std::atomic<std::uint64_t>::is_always_lock_free);

}  // namespace hdrive::log
