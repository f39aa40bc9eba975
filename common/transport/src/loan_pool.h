#pragma once
// LoanPool: the fixed set of sample slots a writer lends when its middleware has no zero-copy
// loans for it (DDS without the iceoryx fast path, the in-memory backend). Allocated once at
// construction, so loan() and give_back() never allocate; one thread uses a pool.

#include <cstddef>
#include <cstdint>
#include <memory>

namespace hdrive::transport::detail {

class LoanPool {
 public:
  static constexpr std::size_t kSlots = 8;  // WriterCore::kMaxLoans: never more are outstanding

  explicit LoanPool(std::size_t sample_size);

  /// A free slot (contents unspecified), or nullptr when all are lent.
  void* take() noexcept;
  /// Returns a slot; pointers that are not this pool's are ignored (false).
  bool give_back(const void* slot) noexcept;

 private:
  std::size_t stride_;  // in max_align_t units, so every slot is aligned for any sample type
  std::unique_ptr<std::max_align_t[]> slots_;
  std::uint32_t used_ = 0;  // bit i: slot i is lent out
};

}  // namespace hdrive::transport::detail

#include "backend.h"

namespace hdrive::transport::detail {

/// A WriterBackend whose loans are LoanPool slots, written by its own copying write(): the DDS
/// backends without zero-copy loans and the in-memory backend.
class PooledWriterBackend : public WriterBackend {
 public:
  explicit PooledWriterBackend(std::size_t sample_size) : pool_(sample_size) {}
  void* loan() noexcept override { return pool_.take(); }
  WriteResult publish(void* sample) noexcept override {
    const WriteResult r = write(sample);
    pool_.give_back(sample);
    return r;
  }
  void release(void* sample) noexcept override { pool_.give_back(sample); }

 private:
  LoanPool pool_;
};

}  // namespace hdrive::transport::detail
