// The Coriolis matrix in Christoffel form (docs/methods.md §4): with H_j = 1/2 dM/dq_j,
//   C_kj = S_kj + A_kj,  S_kj = sum_i (H_i)_kj qd_i = 1/2 Mdot_kj,
//   A_kj = sum_i ((H_j)_ki - (H_k)_ji) qd_i = 1/2 (P_kj - P_jk),  P = d(M qd)/dq.
// S is symmetric and A skew, so each is formed once for the upper triangle and C_jk = S_kj -
// A_kj: Mdot - 2 C = -2 A is skew-symmetric, and C is the one matrix the Christoffel symbols
// define. The 1/2 rides on the seed of the derivatives, where it folds into their constants.
#include "algorithms.hpp"

namespace dhgen {

using GiNaC::ex;

std::vector<ex> coriolis_matrix(Derivation& d, const Program& M) {
  const int n = d.n();
  const Inputs& in = d.in();
  std::vector<std::vector<ex>> H(n);
  for (int j = 0; j < n; ++j)
    H[j] = differentiate(M, {{in.q[j], 1}}, d.alg.policy());
  const auto h = [&](int j, int row, int col) { return H[j][col * n + row]; };
  std::vector<ex> half(n);
  for (int i = 0; i < n; ++i) half[i] = d.alg.reduce(in.qd[i] / 2);
  std::vector<ex> C(n * n);
  for (int k = 0; k < n; ++k)
    for (int j = k; j < n; ++j) {
      ex S = 0, A = 0;
      for (int i = 0; i < n; ++i) {
        S += h(i, k, j) * half[i];
        if (j != k) A += d.alg.reduce(h(j, k, i) - h(k, j, i)) * half[i];
      }
      S = d.alg.reduce(S);
      A = d.alg.reduce(A);
      C[j * n + k] = d.alg.reduce(S + A);
      C[k * n + j] = d.alg.reduce(S - A);
    }
  return C;
}

}  // namespace dhgen
