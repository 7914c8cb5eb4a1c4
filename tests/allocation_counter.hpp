// Counts heap allocations made while `counting_allocations` is set, to check that kernels do
// not allocate. Interposes glibc's malloc, which operator new and Eigen's aligned allocator
// both end in; not under AddressSanitizer, which owns malloc itself, nor off glibc: there
// DHGEN_COUNTS_ALLOCATIONS is 0 and the tests that count skip.
#pragma once

#include <cstddef>
#include <cstdlib>

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DHGEN_UNDER_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(DHGEN_UNDER_ASAN) || !defined(__GLIBC__)
#define DHGEN_COUNTS_ALLOCATIONS 0
#else
#define DHGEN_COUNTS_ALLOCATIONS 1
#endif

namespace dhgen::test {
inline bool counting_allocations = false;
inline long allocations = 0;
}  // namespace dhgen::test

#if DHGEN_COUNTS_ALLOCATIONS
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* malloc(std::size_t size) {
  if (dhgen::test::counting_allocations) ++dhgen::test::allocations;
  return __libc_malloc(size);
}
#endif
