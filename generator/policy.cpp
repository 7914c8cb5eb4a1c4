#include "policy.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "expr.hpp"
#include "simplify.hpp"

namespace dhgen {

using GiNaC::ex;

ex Policy::keep(const ex& e) {
  if (cse_) return recorder_.intern(e);
  if (max_size_ > 0 && expression_size(e) > max_size_)
    throw ClosedFormTooLarge("a closed form exceeds " + std::to_string(max_size_) + " nodes");
  return e;
}

double expanded_terms(const ex& e, double limit, double& inner) {
  const bool sum = GiNaC::is_a<GiNaC::add>(e);
  if (sum || GiNaC::is_a<GiNaC::mul>(e)) {
    double n = sum ? 0 : 1;
    for (std::size_t i = 0; i < e.nops() && n <= limit; ++i) {
      const double t = expanded_terms(e.op(i), limit, inner);
      n = sum ? n + t : n * t;
    }
    return std::min(n, limit + 1);
  }
  if (GiNaC::is_a<GiNaC::power>(e) && GiNaC::is_a<GiNaC::numeric>(e.op(1)) &&
      GiNaC::ex_to<GiNaC::numeric>(e.op(1)).is_integer()) {
    // A positive power of a sum multiplies out; a negative one is 1 / (the positive one).
    const double n = GiNaC::ex_to<GiNaC::numeric>(e.op(1)).to_double();
    const double t =
        std::min(power_terms(expanded_terms(e.op(0), limit, inner), std::abs(n)), limit + 1);
    if (n >= 0) return t;
    inner += t;
    return 1;
  }
  for (std::size_t i = 0; i < e.nops(); ++i) {
    const double t = expanded_terms(e.op(i), limit, inner);
    inner += t;
  }
  return 1;
}

ex Policy::expand(const ex& e) {
  const auto limit = static_cast<double>(budget_.max_terms);
  double inner = 0;
  const double terms = expanded_terms(e, limit, inner);
  if (terms > limit || inner > limit)
    throw ExpressionTooLarge("an expression would expand to more than " +
                             std::to_string(budget_.max_terms) +
                             " terms, the budget of one expression");
  expanded_ += terms + inner;
  if (expanded_ > static_cast<double>(budget_.max_total_terms))
    throw ExpressionTooLarge("its expressions would expand to more than " +
                             std::to_string(budget_.max_total_terms) +
                             " terms in all, the budget of one derivation");
  return e.expand();
}

ex Policy::reduce(const ex& e) {
  const ex expanded = expand(e);
  return keep(trig_ ? simplify_trig(expanded) : expanded);
}

ex Policy::record(const ex& e) { return cse_ ? keep(expand(e)) : reduce(e); }

namespace {

/// d/dx sign(x) = 0 (the Coulomb term's sign, docs/methods.md §4; at x = 0 too, as the sign
/// itself is taken 0 there): GiNaC leaves it as the unevaluated D[0](csgn)(x).
struct DropSignDerivative : GiNaC::map_function {
  ex operator()(const ex& e) override {
    if (GiNaC::is_a<GiNaC::fderivative>(e) &&
        GiNaC::ex_to<GiNaC::function>(e).get_serial() == GiNaC::csgn_SERIAL::serial)
      return 0;
    return e.map(*this);
  }
};

}  // namespace

std::vector<ex> differentiate(const Program& p, const GiNaC::exmap& seeds, Policy& policy) {
  std::map<ex, ex, GiNaC::ex_is_less> derivative(seeds.begin(), seeds.end());
  // d/dx f(s_1, ..., s_k) = sum_j (df/ds_j) (ds_j/dx) over the symbols f uses; trig calls
  // of joint angles are differentiated by GiNaC's chain rule through their argument.
  const auto total = [&](const ex& value) {
    ex sum = 0;
    for (const ex& s : symbols_of(value)) {
      auto it = derivative.find(s);
      if (it == derivative.end() || it->second.is_zero()) continue;
      DropSignDerivative drop_sign_derivative;
      sum += drop_sign_derivative(value.diff(GiNaC::ex_to<GiNaC::symbol>(s))) * it->second;
    }
    return sum;
  };
  for (const Temp& t : p.temps) {
    const ex d = policy.record(total(t.value));
    if (!d.is_zero()) derivative[t.name] = d;
  }
  std::vector<ex> out;
  for (const ex& o : p.outputs) out.push_back(policy.record(total(o)));
  return out;
}

}  // namespace dhgen
