// LoanPool: fixed sample slots for writers without zero-copy loans (loan_pool.h).

#include "loan_pool.h"

namespace hdrive::transport::detail {

LoanPool::LoanPool(std::size_t sample_size)
    : stride_((sample_size + sizeof(std::max_align_t) - 1) / sizeof(std::max_align_t)),
      slots_(std::make_unique<std::max_align_t[]>(stride_ * kSlots)) {}

void* LoanPool::take() noexcept {
  for (std::size_t i = 0; i < kSlots; ++i) {
    if ((used_ & (1u << i)) == 0) {
      used_ |= 1u << i;
      return &slots_[i * stride_];
    }
  }
  return nullptr;
}

bool LoanPool::give_back(const void* slot) noexcept {
  for (std::size_t i = 0; i < kSlots; ++i) {
    if (slot == &slots_[i * stride_]) {
      used_ &= ~(1u << i);
      return true;
    }
  }
  return false;
}

}  // namespace hdrive::transport::detail
