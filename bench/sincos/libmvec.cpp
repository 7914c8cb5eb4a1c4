// glibc's vector math library through `#pragma omp simd`: compiled with -O3 -ffast-math
// -fopenmp-simd (glibc's <math.h> declares the vector variants only under -ffast-math), once
// for SSE (_ZGVbN2v_sin, _ZGVbN2v_cos) and once with -mavx2 (_ZGVdN4v_*).
#include <cmath>

#include "candidates.hpp"

void DHGEN_LIBMVEC_NAME(int n, const double* x, double* s, double* c) {
#pragma omp simd
  for (int i = 0; i < n; ++i) {
    s[i] = std::sin(x[i]);
    c[i] = std::cos(x[i]);
  }
}
