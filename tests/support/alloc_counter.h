// Counts the calling thread's operator new calls (alloc_counter.cpp replaces the global one), to
// show that per-sample calls allocate nothing. Per thread, so a test's own background threads
// and the middleware's never count. Add alloc_counter.cpp to the test's SOURCES.
#pragma once

#include <cstddef>

namespace hdrive::testing {
/// operator new calls made by the calling thread so far.
[[nodiscard]] std::size_t thread_allocations();
}  // namespace hdrive::testing
