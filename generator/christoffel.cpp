// The Coriolis matrix in Christoffel form (docs/methods.md §4): with D_j = dM/dq_j and
// u_j = D_j qd, C_kj = 1/2 (Mdot_kj + (u_j)_k - (u_k)_j), Mdot = sum_j D_j qd_j. C is then
// the one matrix with Mdot - 2 C skew-symmetric that the Christoffel symbols define.
#include "algorithms.hpp"

namespace dhgen {

using GiNaC::ex;

std::vector<ex> coriolis_matrix(Derivation& d, const Program& M) {
  const int n = d.n();
  const Inputs& in = d.in();
  std::vector<std::vector<ex>> D(n);
  for (int j = 0; j < n; ++j) D[j] = differentiate(M, {{in.q[j], 1}}, d.alg.policy());
  std::vector<std::vector<ex>> u(n, std::vector<ex>(n));
  std::vector<ex> Mdot(n * n, 0);
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < n; ++k) {
      ex sum = 0;
      for (int i = 0; i < n; ++i) {
        sum += D[j][i * n + k] * in.qd[i];
        Mdot[i * n + k] += D[j][i * n + k] * in.qd[j];
      }
      u[j][k] = d.alg.reduce(sum);
    }
  std::vector<ex> C(n * n);
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < n; ++k)
      C[j * n + k] = d.alg.reduce((Mdot[j * n + k] + u[j][k] - u[k][j]) / 2);
  return C;
}

}  // namespace dhgen
