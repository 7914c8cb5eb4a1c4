#include "program.hpp"

#include <set>

namespace dhgen {

using GiNaC::ex;

namespace {

using SymbolSet = std::set<ex, GiNaC::ex_is_less>;

void collect_symbols(const ex& e, SymbolSet& out) {
  if (GiNaC::is_a<GiNaC::symbol>(e)) {
    out.insert(e);
    return;
  }
  for (std::size_t i = 0; i < e.nops(); ++i) collect_symbols(e.op(i), out);
}

bool is_trig(const ex& e) {
  return GiNaC::is_the_function<GiNaC::sin_SERIAL>(e) ||
         GiNaC::is_the_function<GiNaC::cos_SERIAL>(e);
}

ex pivot_inverse_eval(const ex& d, const ex& m) {
  if (GiNaC::is_a<GiNaC::numeric>(d) && GiNaC::ex_to<GiNaC::numeric>(d).is_positive()) return 1 / d;
  return pivot_inverse(d, m).hold();
}

}  // namespace

REGISTER_FUNCTION(pivot_inverse, eval_func(pivot_inverse_eval))

bool is_pivot_inverse(const ex& e) { return GiNaC::is_the_function<pivot_inverse_SERIAL>(e); }

SymbolSet symbols_of(const ex& e) {
  SymbolSet out;
  collect_symbols(e, out);
  return out;
}

bool is_trivial(const ex& e) {
  if (GiNaC::is_a<GiNaC::numeric>(e) || GiNaC::is_a<GiNaC::symbol>(e) || is_trig(e)) return true;
  if (GiNaC::is_a<GiNaC::mul>(e) && e.nops() == 2) {
    const ex& coeff = e.op(e.nops() - 1);
    return (coeff == -1) && (GiNaC::is_a<GiNaC::symbol>(e.op(0)) || is_trig(e.op(0)));
  }
  return false;
}

ex Recorder::intern(const ex& e) {
  if (is_trivial(e)) return e;
  if (auto it = memo_.find(e); it != memo_.end()) return it->second;
  if (auto it = memo_.find(-e); it != memo_.end()) return -it->second;
  GiNaC::symbol name("t" + std::to_string(temps_.size()));
  temps_.push_back({name, e});
  memo_.emplace(e, name);
  return name;
}

Program Recorder::program(const std::vector<ex>& outputs) const {
  return eliminate_dead_code(Program{temps_, outputs});
}

Program eliminate_dead_code(const Program& p) {
  SymbolSet live;
  for (const ex& o : p.outputs) collect_symbols(o, live);
  std::vector<Temp> kept;
  for (auto it = p.temps.rbegin(); it != p.temps.rend(); ++it) {
    if (live.count(it->name) == 0) continue;
    collect_symbols(it->value, live);
    kept.push_back(*it);
  }
  return Program{std::vector<Temp>(kept.rbegin(), kept.rend()), p.outputs};
}

}  // namespace dhgen
