#include "simplify.hpp"

#include <set>

namespace dhgen {

using GiNaC::ex;

std::size_t expression_size(const ex& e) {
  std::size_t n = 0;
  for (GiNaC::const_preorder_iterator it = e.preorder_begin(); it != e.preorder_end(); ++it) ++n;
  return n;
}

ex simplify_trig(const ex& e) {
  // Angles whose sine and cosine both appear squared.
  std::set<ex, GiNaC::ex_is_less> angles;
  for (GiNaC::const_preorder_iterator it = e.preorder_begin(); it != e.preorder_end(); ++it)
    if (GiNaC::is_a<GiNaC::power>(*it) && it->op(1).is_equal(2) &&
        GiNaC::is_the_function<GiNaC::sin_SERIAL>(it->op(0)))
      angles.insert(it->op(0).op(0));
  ex best = e;
  for (const ex& x : angles) {
    if (!best.has(GiNaC::pow(GiNaC::cos(x), 2))) continue;
    const ex s2 = GiNaC::pow(GiNaC::sin(x), 2), c2 = GiNaC::pow(GiNaC::cos(x), 2);
    for (const auto& [from, to] : {std::pair{s2, 1 - c2}, std::pair{c2, 1 - s2}}) {
      const ex candidate = best.subs(from == to).expand();
      if (expression_size(candidate) < expression_size(best)) best = candidate;
    }
  }
  return best;
}

}  // namespace dhgen
