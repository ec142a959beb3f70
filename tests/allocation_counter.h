// Test support: replaces the global operator new/delete with counting versions, for tests
// that a step function allocates nothing. Include in exactly one file of a test program.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

namespace tl::testing {
inline std::atomic<long> g_allocations{0};
inline int* volatile g_escape = nullptr;  // keeps a self-check's allocation from being elided

// Allocations made while f runs.
template <class F>
long AllocationsDuring(F&& f) {
  const long before = g_allocations.load();
  f();
  return g_allocations.load() - before;
}

// One allocation the compiler cannot elide: shows the counter is the one in use.
inline long SelfCheckAllocations() {
  return AllocationsDuring([] {
    g_escape = new int(1);
    delete g_escape;
  });
}
}  // namespace tl::testing

// GCC's -Wmismatched-new-delete sees malloc/free through the replaced operators and warns
// although the pair is consistent.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  ++tl::testing::g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
