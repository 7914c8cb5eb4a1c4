// templates/abi/kernel_sincos.h compiled with -mavx2: 4 lanes instead of SSE2's 2.
#include "candidates.hpp"
#include "kernel_sincos.h"

void dhgen_avx2_sincos(int n, const double* x, double* s, double* c) {
  dhgen::trig::sincos(n, x, s, c);
}
