#include "alloc_counter.h"

#include <cstdlib>
#include <new>

// GCC 12 pairs the replaced operator new with std::free and warns; both sides are malloc/free.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
namespace {
thread_local std::size_t g_allocations = 0;
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

std::size_t hdrive::testing::thread_allocations() { return g_allocations; }
