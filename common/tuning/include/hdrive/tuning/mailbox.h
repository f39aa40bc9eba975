// A lock-free single-slot mailbox between one requesting thread (off the loop: it validates and
// prepares, which may allocate and throw) and one loop thread (which takes the prepared value at
// a cycle boundary without allocating, locking or throwing, and answers).
//
//   requester: post(value) -> ... -> take_answer() frees the slot
//   loop:      pending() -> (apply) -> answer(result)
//
// The slot cycles empty -> posted -> answered -> empty; each transition is made by one side only
// and published with release/acquire, so the value and the answer are plain copies (T and A must
// be trivially copyable: the loop copies them without allocating).
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <type_traits>

namespace hdrive::tuning {

template <class T, class A>
class Mailbox {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_copyable_v<A>);

 public:
  /// Requester: false while an earlier value is posted or its answer not yet taken.
  bool post(const T& value) {
    if (state_.load(std::memory_order_acquire) != kEmpty) return false;
    value_ = value;
    state_.store(kPosted, std::memory_order_release);
    return true;
  }
  /// Requester: the answer once the loop gave it (the slot is then free again).
  std::optional<A> take_answer() {
    if (state_.load(std::memory_order_acquire) != kAnswered) return std::nullopt;
    const A a = answer_;
    state_.store(kEmpty, std::memory_order_release);
    return a;
  }
  /// Requester: true while a posted value waits for the loop.
  [[nodiscard]] bool busy() const { return state_.load(std::memory_order_acquire) != kEmpty; }

  /// Loop: the posted value, or nullptr. Valid until answer().
  [[nodiscard]] const T* pending() const noexcept {
    return state_.load(std::memory_order_acquire) == kPosted ? &value_ : nullptr;
  }
  /// Loop: answers the pending value (call only after pending() returned it).
  void answer(const A& a) noexcept {
    answer_ = a;
    state_.store(kAnswered, std::memory_order_release);
  }

 private:
  static constexpr std::uint8_t kEmpty = 0, kPosted = 1, kAnswered = 2;
  std::atomic<std::uint8_t> state_{kEmpty};
  T value_{};
  A answer_{};
};

}  // namespace hdrive::tuning
