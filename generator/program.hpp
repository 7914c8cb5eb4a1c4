// A kernel as straight-line code: a list of temporaries and the outputs that use them.
//
// Derivation records every non-trivial intermediate quantity as a temporary while it
// derives (as SymPyBotics does, through a CSE policy: policy.hpp), so expressions stay small:
// a temporary's definition uses only earlier temporaries, the kernel's input symbols and
// sin/cos of joint angles. Printing (printer.hpp) works on this plain data.
#pragma once

#include <ginac/ginac.h>

#include <map>
#include <set>
#include <string>
#include <vector>

namespace dhgen {

struct Temp {
  GiNaC::symbol name;
  GiNaC::ex value;
};

/// Straight-line code: temps[i].value may use temps[0..i-1] only.
struct Program {
  std::vector<Temp> temps;
  std::vector<GiNaC::ex> outputs;
};

/// Records temporaries while an algorithm derives. Identical definitions (up to sign) are
/// recorded once: common subexpressions are shared as they appear.
class Recorder {
 public:
  /// Returns `e` itself when it is trivial (number, symbol, sign times symbol, sin/cos of a
  /// joint angle); otherwise a temporary standing for it.
  GiNaC::ex intern(const GiNaC::ex& e);
  /// The program computing `outputs` from the temporaries recorded so far.
  Program program(const std::vector<GiNaC::ex>& outputs) const;
  const std::vector<Temp>& temps() const { return temps_; }

 private:
  std::vector<Temp> temps_;
  std::map<GiNaC::ex, GiNaC::ex, GiNaC::ex_is_less> memo_;
};

/// pivot_inverse(d, m): 1/d for a pivot d of a factorisation of M whose diagonal entry was m.
/// It stays a call unless d is a positive number; the generated code's pivot_inverse returns
/// NaN when d is not above 1e-12 m, which flags a singular M (docs/methods.md §4).
DECLARE_FUNCTION_2P(pivot_inverse)
bool is_pivot_inverse(const GiNaC::ex& e);

/// True for numbers, symbols, -symbol and sin/cos calls: values that cost nothing to reuse.
bool is_trivial(const GiNaC::ex& e);

/// Keeps only the temporaries the outputs need, in their order.
Program eliminate_dead_code(const Program& p);

/// Values of symbols in double precision (inputs and parameters).
using SymbolValues = std::map<GiNaC::ex, double, GiNaC::ex_is_less>;

/// The outputs of `p` in double precision, `inputs` holding the value of every input symbol
/// it uses (throws std::invalid_argument naming a symbol without one): the generator's own
/// numeric evaluation of a kernel, e.g. for the base parameters (base_parameters.hpp).
std::vector<double> evaluate(const Program& p, const SymbolValues& inputs);

/// The symbols `e` uses (inputs and temporaries), in GiNaC's canonical order.
std::set<GiNaC::ex, GiNaC::ex_is_less> symbols_of(const GiNaC::ex& e);

}  // namespace dhgen
