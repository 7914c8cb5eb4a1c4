// The Coriolis matrix in Christoffel form (docs/methods.md §4) from the derivatives of M,
// regrouped as a symmetric plus a skew part: with P = d(M qd)/dq, P_kj = sum_i dM_ki/dq_j qd_i,
//   C_kj = sum_i 1/2 (dM_kj/dq_i + dM_ki/dq_j - dM_ij/dq_k) qd_i = 1/2 Mdot_kj + W_kj,
//   W = 1/2 (P - P^T).
// 1/2 Mdot_kj and W_kj are formed once, for k <= j, and serve both C_kj and C_jk =
// 1/2 Mdot_kj - W_kj; the 1/2 multiplies qd once. Mdot - 2 C = -2 W is skew-symmetric.
#include "algorithms.hpp"

namespace dhgen {

using GiNaC::ex;

std::vector<ex> coriolis_matrix(Derivation& d, const Program& M) {
  const int n = d.n();
  const Inputs& in = d.in();
  std::vector<std::vector<ex>> D(n);
  for (int i = 0; i < n; ++i) D[i] = differentiate(M, {{in.q[i], 1}}, d.alg.policy());
  const auto dM = [&](int i, int row, int col) { return D[i][col * n + row]; };  // dM_rc/dq_i
  std::vector<ex> half_qd(n);
  for (int i = 0; i < n; ++i) half_qd[i] = d.alg.reduce(in.qd[i] / 2);
  std::vector<ex> C(n * n);
  for (int k = 0; k < n; ++k)
    for (int j = k; j < n; ++j) {
      ex half_mdot = 0, W = 0;
      for (int i = 0; i < n; ++i) {
        half_mdot += dM(i, k, j) * half_qd[i];
        if (j != k) W += d.alg.reduce(dM(j, k, i) - dM(k, j, i)) * half_qd[i];
      }
      half_mdot = d.alg.reduce(half_mdot);
      W = d.alg.reduce(W);
      C[j * n + k] = d.alg.reduce(half_mdot + W);
      C[k * n + j] = d.alg.reduce(half_mdot - W);
    }
  return C;
}

}  // namespace dhgen
