// A kernel as straight-line code: a list of temporaries and the outputs that use them.
//
// Derivation records every non-trivial intermediate quantity as a temporary while it
// derives (as SymPyBotics does), so expressions stay small: a temporary's definition uses
// only earlier temporaries, the kernel's input symbols and sin/cos of joint angles. The
// stages after derivation (simplification, CSE, printing) work on this plain data.
#pragma once

#include <ginac/ginac.h>

#include <map>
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

/// True for numbers, symbols, -symbol and sin/cos calls: values that cost nothing to reuse.
bool is_trivial(const GiNaC::ex& e);

/// Keeps only the temporaries the outputs need, in their order.
Program eliminate_dead_code(const Program& p);

/// Forward-mode derivative of the outputs: `seeds` maps each input symbol to its
/// derivative (e.g. q_i -> qd_i for a time derivative, q_j -> 1 for d/dq_j). Temporaries of
/// the derivative are recorded in `rec` after those of `p`, which `rec` must already hold.
std::vector<GiNaC::ex> differentiate(const Program& p, const GiNaC::exmap& seeds, Recorder& rec);

}  // namespace dhgen
