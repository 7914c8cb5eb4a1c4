// The candidates bench_sincos.cpp times for the generated kernels' sines and cosines, each
// `void f(int n, const double* x, double* s, double* c)`: s[i] = sin x[i], c[i] = cos x[i].
// Each is compiled in a file of its own, with the flags it needs (CMakeLists.txt).
#pragma once

void libmvec_sse_sincos(int n, const double* x, double* s, double* c);   // -ffast-math, 2 lanes
void libmvec_avx2_sincos(int n, const double* x, double* s, double* c);  // -ffast-math -mavx2
void dhgen_avx2_sincos(int n, const double* x, double* s, double* c);    // kernel_sincos.h, -mavx2
