// Counts every operator new of the test program (alloc_counter.cpp replaces the global one), to
// show that the per-sample calls make no allocation.
#pragma once

namespace hdrive::bridge::testing {
[[nodiscard]] long allocation_count();
}
