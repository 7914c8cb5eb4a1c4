#include "simplify.hpp"

#include <algorithm>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace dhgen {

using GiNaC::ex;

std::size_t expression_size(const ex& e) {
  std::size_t n = 0;
  for (GiNaC::const_preorder_iterator it = e.preorder_begin(); it != e.preorder_end(); ++it) ++n;
  return n;
}

namespace {

/// A text of `e` that orders sums and products by their operands' own texts: the same in every
/// run, where GiNaC's canonical order is not (its hashes follow the addresses it is loaded at).
std::string stable_key(const ex& e) {
  std::ostringstream os;
  if (GiNaC::is_a<GiNaC::add>(e) || GiNaC::is_a<GiNaC::mul>(e)) {
    std::vector<std::string> keys;
    for (std::size_t i = 0; i < e.nops(); ++i) keys.push_back(stable_key(e.op(i)));
    std::sort(keys.begin(), keys.end());
    os << (GiNaC::is_a<GiNaC::add>(e) ? "+(" : "*(");
    for (const std::string& k : keys) os << k << ',';
    os << ')';
  } else if (GiNaC::is_a<GiNaC::symbol>(e) || GiNaC::is_a<GiNaC::numeric>(e) || e.nops() == 0) {
    os << e;
  } else {
    os << (GiNaC::is_a<GiNaC::function>(e) ? GiNaC::ex_to<GiNaC::function>(e).get_name()
                                           : std::string(GiNaC::is_a<GiNaC::power>(e) ? "^" : "?"))
       << '(';
    for (std::size_t i = 0; i < e.nops(); ++i) os << stable_key(e.op(i)) << ',';
    os << ')';
  }
  return os.str();
}

}  // namespace

ex simplify_trig(const ex& e) {
  // Angles whose sine and cosine both appear squared, in an order that does not depend on
  // GiNaC's hashes (which follow the addresses a run happens to load at): the greedy choice
  // below depends on the order, and the generator's output must not.
  std::map<std::string, ex> by_key;
  for (GiNaC::const_preorder_iterator it = e.preorder_begin(); it != e.preorder_end(); ++it)
    if (GiNaC::is_a<GiNaC::power>(*it) && it->op(1).is_equal(2) &&
        GiNaC::is_the_function<GiNaC::sin_SERIAL>(it->op(0)))
      by_key.emplace(stable_key(it->op(0).op(0)), it->op(0).op(0));
  std::vector<ex> angles;
  for (const auto& [key, x] : by_key) angles.push_back(x);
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

namespace {

/// A sum as its monomials (each term without its numeric coefficient) and their coefficients.
using Terms = std::map<ex, GiNaC::numeric, GiNaC::ex_is_less>;

Terms terms_of(const ex& e) {
  Terms out;
  const auto add_term = [&](const ex& t) {
    GiNaC::numeric coeff = 1;
    ex monomial = 1;
    const auto take = [&](const ex& f) {
      if (GiNaC::is_a<GiNaC::numeric>(f))
        coeff *= GiNaC::ex_to<GiNaC::numeric>(f);
      else
        monomial *= f;
    };
    if (GiNaC::is_a<GiNaC::mul>(t))
      for (std::size_t i = 0; i < t.nops(); ++i) take(t.op(i));
    else
      take(t);
    out[monomial] += coeff;
  };
  const ex expanded = e.expand();
  if (GiNaC::is_a<GiNaC::add>(expanded))
    for (std::size_t i = 0; i < expanded.nops(); ++i) add_term(expanded.op(i));
  else
    add_term(expanded);
  return out;
}

bool is_sin(const ex& e) { return GiNaC::is_the_function<GiNaC::sin_SERIAL>(e); }
bool is_cos(const ex& e) { return GiNaC::is_the_function<GiNaC::cos_SERIAL>(e); }

/// The distinct sines and cosines a monomial has as factors (or as bases of its powers).
std::vector<ex> trig_factors(const ex& monomial) {
  std::vector<ex> out;
  const auto note = [&](const ex& f) {
    const ex base =
        GiNaC::is_a<GiNaC::power>(f) && f.op(1).info(GiNaC::info_flags::posint) ? f.op(0) : f;
    if (is_sin(base) || is_cos(base)) out.push_back(base);
  };
  if (GiNaC::is_a<GiNaC::mul>(monomial))
    for (std::size_t i = 0; i < monomial.nops(); ++i) note(monomial.op(i));
  else
    note(monomial);
  return out;
}

/// One contraction of `terms` (see contract_angle_sums) if it has one.
bool contract_once(Terms& terms) {
  // Which pair contracts first decides the result: the terms and their factors are taken in
  // stable_key's order, not GiNaC's.
  std::vector<std::pair<std::string, Terms::iterator>> order;
  for (auto it = terms.begin(); it != terms.end(); ++it)
    order.emplace_back(stable_key(it->first), it);
  std::sort(order.begin(), order.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [key, it] : order) {
    const ex monomial = it->first;
    const GiNaC::numeric coeff = it->second;
    std::vector<ex> trig = trig_factors(monomial);
    std::sort(trig.begin(), trig.end(),
              [](const ex& a, const ex& b) { return stable_key(a) < stable_key(b); });
    for (std::size_t i = 0; i < trig.size(); ++i) {
      for (std::size_t j = 0; j < trig.size(); ++j) {
        const ex &a = trig[i], &b = trig[j];
        const ex x = a.op(0), y = b.op(0);
        if (i == j || x.is_equal(y) || !is_cos(b)) continue;
        // cos x cos y - sin x sin y = cos(x + y); sin x cos y + cos x sin y = sin(x + y).
        const bool cosine = is_cos(a);
        if (cosine && i > j) continue;  // each pair of cosines once
        const ex rest = monomial / (a * b);
        const ex partner =
            cosine ? rest * GiNaC::sin(x) * GiNaC::sin(y) : rest * GiNaC::cos(x) * GiNaC::sin(y);
        const auto found = terms.find(partner);
        if (found == terms.end() || found->second != (cosine ? -coeff : coeff)) continue;
        const ex sum = rest * (cosine ? GiNaC::cos(x + y) : GiNaC::sin(x + y));
        terms.erase(found);
        terms.erase(it);
        for (const auto& [m, k] : terms_of(coeff * sum)) {
          terms[m] += k;
          if (terms[m].is_zero()) terms.erase(m);
        }
        return true;
      }
    }
  }
  return false;
}

}  // namespace

ex contract_angle_sums(const ex& e) {
  Terms terms = terms_of(e);
  while (contract_once(terms)) {
  }
  ex out = 0;
  for (const auto& [monomial, coeff] : terms) out += coeff * monomial;
  return out;
}

}  // namespace dhgen
