// The Coriolis matrix in Christoffel form (docs/methods.md §4) from the derivatives of M.
// With D_i = dM/dq_i and P = d(M qd)/dq (P_kj = sum_i (D_j)_ki qd_i),
//   C_kj = sum_i 1/2 ((D_i)_kj + (D_j)_ki - (D_k)_ij) qd_i = S_kj + A_kj,
//   S = 1/2 Mdot (symmetric),  A = 1/2 (P - P^T) (skew),
// so each of S and A is formed once, for the upper triangle, and C_jk = S_kj - A_kj. Then
// Mdot - 2C = -2A is skew-symmetric by construction. Before, every entry of C summed its own
// n derivatives of Mdot, P and P^T; sharing S and A between C_kj and C_jk and folding the 1/2
// into qd/2 (n multiplications, not n^2) takes the PUMA 560's C from 908 to 733 operations.
#include "algorithms.hpp"

namespace dhgen {

using GiNaC::ex;

std::vector<ex> coriolis_matrix(Derivation& d, const Program& M) {
  const int n = d.n();
  const Inputs& in = d.in();
  std::vector<std::vector<ex>> D(n);
  for (int i = 0; i < n; ++i) D[i] = differentiate(M, {{in.q[i], 1}}, d.alg.policy());
  const auto dM = [&](int i, int row, int col) { return D[i][col * n + row]; };  // dM_rc/dq_i
  std::vector<ex> half(n);
  for (int i = 0; i < n; ++i) half[i] = d.alg.reduce(in.qd[i] / 2);
  std::vector<ex> C(n * n);
  for (int k = 0; k < n; ++k)
    for (int j = k; j < n; ++j) {
      ex S = 0, A = 0;
      for (int i = 0; i < n; ++i) {
        S += dM(i, k, j) * half[i];
        if (j != k) A += d.alg.reduce(dM(j, k, i) - dM(k, j, i)) * half[i];
      }
      S = d.alg.reduce(S);
      A = d.alg.reduce(A);
      C[j * n + k] = d.alg.reduce(S + A);
      C[k * n + j] = d.alg.reduce(S - A);
    }
  return C;
}

}  // namespace dhgen
