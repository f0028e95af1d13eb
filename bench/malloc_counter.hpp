// Counts every malloc-family call of the process while enabled, for the allocation-free tests of
// real-time code (as Drake's LimitMalloc) and `seqsync bench`. operator new, Eigen and MuJoCo all
// allocate through malloc, so counting malloc catches them all. Include in exactly one source file
// of a program. Sanitizers interpose malloc themselves: there SEQSYNC_COUNT_MALLOC is 0 and tests skip.
#pragma once

#include <atomic>
#include <cstddef>

#if defined(__SANITIZE_ADDRESS__)
#define SEQSYNC_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SEQSYNC_COUNT_MALLOC 0
#endif
#endif
#ifndef SEQSYNC_COUNT_MALLOC
#define SEQSYNC_COUNT_MALLOC 1
#endif

namespace seqsync::test {
inline std::atomic<bool> g_counting{false};
inline std::atomic<long> g_allocations{0};

}  // namespace seqsync::test

#if SEQSYNC_COUNT_MALLOC
extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* __libc_memalign(size_t, size_t);
inline void count_allocation() {
  if (seqsync::test::g_counting.load(std::memory_order_relaxed)) seqsync::test::g_allocations++;
}
void* malloc(size_t n) {
  count_allocation();
  return __libc_malloc(n);
}
void* calloc(size_t n, size_t m) {
  count_allocation();
  return __libc_calloc(n, m);
}
void* realloc(void* p, size_t n) {
  count_allocation();
  return __libc_realloc(p, n);
}
void* memalign(size_t a, size_t n) {
  count_allocation();
  return __libc_memalign(a, n);
}
int posix_memalign(void** p, size_t a, size_t n) {
  count_allocation();
  *p = __libc_memalign(a, n);
  return *p ? 0 : 12;
}
void* aligned_alloc(size_t a, size_t n) {
  count_allocation();
  return __libc_memalign(a, n);
}
}
#endif
