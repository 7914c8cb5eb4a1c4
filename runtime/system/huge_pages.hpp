// Transparent huge pages under large result arrays (Linux; a hint elsewhere ignored).
#pragma once

#include <cstddef>

namespace dhgen {

/// Asks Linux for transparent huge pages under `bytes` bytes at `data` before they are first
/// written: the 4 kB page faults of a result of tens or hundreds of MB (a long trajectory, a
/// 1000 x 1000 map and its CSV text) cost about as much as computing it. A hint only; nothing
/// changes where it is not honoured.
void advise_huge_pages(void* data, std::size_t bytes);

template <class T>
void advise_huge_pages(T* data, std::ptrdiff_t count) {
  advise_huge_pages(static_cast<void*>(data), static_cast<std::size_t>(count) * sizeof(T));
}

/// Maps the pages under `bytes` bytes at `data` now, in one call (Linux 5.14's
/// MADV_POPULATE_WRITE), instead of one page fault per page when first written: after
/// advise_huge_pages, a long trajectory's 40 MB result then costs about 20 huge-page
/// allocations. A hint only; nothing changes where it is not honoured.
void map_pages_now(void* data, std::size_t bytes);

template <class T>
void map_pages_now(T* data, std::ptrdiff_t count) {
  map_pages_now(static_cast<void*>(data), static_cast<std::size_t>(count) * sizeof(T));
}

}  // namespace dhgen
