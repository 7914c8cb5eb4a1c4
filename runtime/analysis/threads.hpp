// How many OpenMP threads an analysis's parallel loop runs on.
#pragma once

#include "kernels.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace dhgen {

/// `requested` (0: every core), or 1 for a backend that keeps mutable work data (KDL's
/// solvers: Kernels::thread_safe) or a build without OpenMP.
inline int analysis_threads(const Kernels& kernels, int requested) {
#ifdef _OPENMP
  if (!kernels.thread_safe()) return 1;
  return requested > 0 ? requested : omp_get_max_threads();
#else
  (void)kernels, (void)requested;
  return 1;
#endif
}

}  // namespace dhgen
