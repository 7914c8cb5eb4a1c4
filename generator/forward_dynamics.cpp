// Forward dynamics and the inverse mass matrix from the closed-form M (docs/methods.md §4):
// Featherstone's LTL factorisation M = L^T D L (RBDA 6.5, tables 6.3 and 6.4), emitted as
// straight-line code. For a chain it needs no fill-in beyond M itself, and every entry that
// M's structure makes zero stays an exact zero that costs nothing.
#include <cmath>

#include "algorithms.hpp"

namespace dhgen {

using GiNaC::ex;

LtlFactors ltl_factorise(Derivation& d, const std::vector<ex>& M) {
  Algebra& alg = d.alg;
  const int n = static_cast<int>(std::lround(std::sqrt(static_cast<double>(M.size()))));
  std::vector<ex> H = M;  // H(i, j) = H[j n + i]; only the lower triangle is used
  const auto h = [&](int i, int j) -> ex& { return H[j * n + i]; };
  LtlFactors out;
  out.inverse_pivot.resize(n);
  out.pivot.resize(n);
  // Table 6.3 with parent(k) = k - 1: eliminate row k from the bottom up.
  for (int k = n - 1; k >= 0; --k) {
    out.pivot[k] = h(k, k);
    const ex inverse = alg.reduce(pivot_inverse(h(k, k), M[k * n + k]));
    out.inverse_pivot[k] = inverse;
    for (int i = k - 1; i >= 0; --i) {
      const ex a = alg.reduce(h(k, i) * inverse);
      for (int j = i; j >= 0; --j) h(i, j) = alg.reduce(h(i, j) - a * h(k, j));
      h(k, i) = a;
    }
  }
  out.L = H;
  return out;
}

/// x = M^-1 b = L^-1 D^-1 L^-T b (table 6.4): b <- L^-T b from the bottom, scale by D^-1,
/// then x <- L^-1 x from the top.
std::vector<ex> ltl_solve(Derivation& d, const LtlFactors& f, std::vector<ex> b) {
  Algebra& alg = d.alg;
  const int n = static_cast<int>(b.size());
  const auto L = [&](int i, int j) { return f.L[j * n + i]; };
  for (int k = n - 1; k >= 0; --k)
    for (int i = k - 1; i >= 0; --i) b[i] = alg.reduce(b[i] - L(k, i) * b[k]);
  for (int k = 0; k < n; ++k) b[k] = alg.reduce(b[k] * f.inverse_pivot[k]);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < i; ++j) b[i] = alg.reduce(b[i] - L(i, j) * b[j]);
  return b;
}

std::vector<ex> forward_dynamics(Derivation& d) {
  const std::vector<ex> M = mass_matrix(d);
  NewtonEulerTerms bias;  // C qd + g
  bias.acceleration = false;
  const std::vector<ex> b = newton_euler(d, bias);
  const std::vector<ex> friction = joint_friction(d);  // tau_f(qd); M holds the rotor inertias
  std::vector<ex> rhs(d.n());
  for (int k = 0; k < d.n(); ++k) rhs[k] = d.alg.reduce(d.in().qdd[k] - b[k] - friction[k]);
  return ltl_solve(d, ltl_factorise(d, M), rhs);
}

std::vector<ex> mass_matrix_inverse(Derivation& d) {
  Algebra& alg = d.alg;
  const int n = d.n();
  const LtlFactors f = ltl_factorise(d, mass_matrix(d));
  // Linv = L^-1, unit lower triangular: Linv(i, j) = -sum_{j <= k < i} L(i, k) Linv(k, j).
  std::vector<ex> Linv(n * n, 0);
  for (int j = 0; j < n; ++j) {
    Linv[j * n + j] = 1;
    for (int i = j + 1; i < n; ++i) {
      ex sum = 0;
      for (int k = j; k < i; ++k) sum -= f.L[k * n + i] * Linv[j * n + k];
      Linv[j * n + i] = alg.reduce(sum);
    }
  }
  // (M^-1)(i, j) = sum_{k <= min(i, j)} Linv(i, k) Linv(j, k) / D_k.
  std::vector<ex> W(n * n, 0);  // W(j, k) = Linv(j, k) / D_k
  for (int k = 0; k < n; ++k)
    for (int j = k; j < n; ++j) W[k * n + j] = alg.reduce(Linv[k * n + j] * f.inverse_pivot[k]);
  std::vector<ex> out(n * n);
  for (int j = 0; j < n; ++j)
    for (int i = j; i < n; ++i) {
      ex sum = 0;
      for (int k = 0; k <= j; ++k) sum += Linv[k * n + i] * W[k * n + j];
      out[j * n + i] = out[i * n + j] = alg.reduce(sum);
    }
  return out;
}

}  // namespace dhgen
