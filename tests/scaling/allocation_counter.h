#pragma once
// Test-only: counts global operator new calls so a test can assert that a per-tick function does not allocate.
// Include in exactly one translation unit of a test binary (it replaces the global allocation functions).

#include <atomic>
#include <cstdlib>
#include <new>

namespace nanoteleop::testing {
inline std::atomic<long> g_allocation_count{0};
}  // namespace nanoteleop::testing

// GCC's -Wmismatched-new-delete misfires when these replacements are inlined into the including translation unit's
// own new/delete pairs (malloc/free inside matching replacements); the pairing is correct.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  nanoteleop::testing::g_allocation_count.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop
