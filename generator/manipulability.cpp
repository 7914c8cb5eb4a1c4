// The Jacobian's derivatives dJ/dq_k and the gradient of the manipulability
// w = sqrt(det(J J^T)) (docs/methods.md §3), from the program of the task-row Jacobian.
#include "algorithms.hpp"

namespace dhgen {

using GiNaC::ex;

namespace {

/// The blocks dJ/dq_k of the task-row Jacobian J (given), one per joint.
std::vector<std::vector<ex>> jacobian_derivatives(Derivation& d, const std::vector<ex>& J) {
  const Program program = d.alg.policy().program(J);
  std::vector<std::vector<ex>> out;
  for (const GiNaC::symbol& q : d.in().q)
    out.push_back(differentiate(program, {{q, 1}}, d.alg.policy()));
  return out;
}

}  // namespace

std::vector<ex> jacobian_hessian(Derivation& d) {
  std::vector<ex> all;
  for (const auto& block : jacobian_derivatives(d, task_jacobian(d, joint_poses(d))))
    all.insert(all.end(), block.begin(), block.end());
  return all;
}

/// With A = J J^T (m x m) and P = A^-1 J (m x n), tr(J^+ dJ_k) = tr(J^T A^-1 dJ_k) is the
/// entrywise product sum_ij P_ij (dJ_k)_ij, so dw/dq_k = w sum_ij P_ij (dJ_k)_ij.
std::vector<ex> manipulability_gradient(Derivation& d) {
  Algebra& alg = d.alg;
  const int n = d.n();
  const std::vector<ex> J = task_jacobian(d, joint_poses(d));
  const int m = static_cast<int>(J.size()) / n;
  const std::vector<std::vector<ex>> dJ = jacobian_derivatives(d, J);
  std::vector<ex> A(m * m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j <= i; ++j) {
      ex sum = 0;
      for (int k = 0; k < n; ++k) sum += J[k * m + i] * J[k * m + j];
      A[j * m + i] = A[i * m + j] = alg.reduce(sum);
    }
  const LtlFactors f = ltl_factorise(d, A);
  ex det = 1;
  for (const ex& pivot : f.pivot) det *= pivot;
  const ex w = alg.reduce(sqrt(alg.reduce(det)));
  std::vector<ex> P(m * n);  // A^-1 J, column by column
  for (int c = 0; c < n; ++c) {
    const std::vector<ex> x =
        ltl_solve(d, f, std::vector<ex>(J.begin() + c * m, J.begin() + (c + 1) * m));
    std::copy(x.begin(), x.end(), P.begin() + c * m);
  }
  std::vector<ex> out(n);
  for (int k = 0; k < n; ++k) {
    ex trace = 0;
    for (int e = 0; e < m * n; ++e) trace += P[e] * dJ[k][e];
    out[k] = alg.reduce(w * alg.reduce(trace));
  }
  return out;
}

}  // namespace dhgen
