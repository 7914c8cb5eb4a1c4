// The reduction policy: what happens to every expression an algorithm forms.
//
// The derivation (algorithms.hpp) never decides by itself whether an intermediate quantity is
// expanded, simplified or shared: it hands each one to the Policy it was given, as SymPyBotics
// passes its subexpression collector into its Newton-Euler generator. The same derivation
// then gives the straight-line programs of the generated code (cse_trig), plain expanded
// values (identity, as the chain builder uses) or per-entry closed forms for LaTeX
// (closed_form), docs/design.md (Stages).
#pragma once

#include <ginac/ginac.h>

#include <cstddef>
#include <stdexcept>
#include <vector>

#include "program.hpp"

namespace dhgen {

/// Thrown by a closed_form policy when an expression grows past its size limit.
struct ClosedFormTooLarge : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The work one derivation may do (docs/design.md, Untrusted input): before the policy expands
/// an expression it bounds the terms of the expanded form from the unexpanded one (a sum adds
/// its terms' counts, a product multiplies its factors', a power of a sum is a multinomial),
/// and refuses one beyond `max_terms`, or one that would take the terms of everything the
/// derivation has expanded beyond `max_total_terms`. A model whose values multiply out to huge
/// polynomials then fails within seconds instead of exhausting memory.
struct Budget {
  std::size_t max_terms = 20000;
  std::size_t max_total_terms = 2000000;
};

/// Thrown when a derivation would exceed its Budget; what() says which bound and by how much.
struct ExpressionTooLarge : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Upper bound on the number of terms of `e.expand()`, at most `limit + 1` (the count stops
/// there), read from `e` without expanding it. Arguments of functions and bases of
/// non-polynomial powers count towards `inner`, which bounds their expansions.
double expanded_terms(const GiNaC::ex& e, double limit, double& inner);

class Policy {
 public:
  /// Expanded, nothing else (exact constants, the chain builder).
  /// Every policy expands within `budget` and throws ExpressionTooLarge beyond it.
  static Policy identity(Budget budget = {}) { return Policy(false, false, 0, budget); }
  /// Expanded and recorded as temporaries (common subexpressions shared as they appear).
  static Policy cse(Budget budget = {}) { return Policy(true, false, 0, budget); }
  /// Expanded, trigonometrically simplified (simplify.hpp) and recorded: the generated code.
  static Policy cse_trig(Budget budget = {}) { return Policy(true, true, 0, budget); }
  /// Expanded and trigonometrically simplified, never recorded: every value is a closed form
  /// in the inputs. Throws ClosedFormTooLarge once a value has more than `max_size` nodes.
  static Policy closed_form(std::size_t max_size, Budget budget = {}) {
    return Policy(false, true, max_size, budget);
  }

  /// An intermediate quantity as the policy keeps it.
  GiNaC::ex reduce(const GiNaC::ex& e);
  /// A derivative (differentiate): with CSE expanded and recorded but not simplified again
  /// (it is formed from simplified values); without, reduced.
  GiNaC::ex record(const GiNaC::ex& e);
  /// The program computing `outputs` from the temporaries recorded so far (none without CSE).
  Program program(const std::vector<GiNaC::ex>& outputs) const {
    return recorder_.program(outputs);
  }

 private:
  Policy(bool cse, bool trig, std::size_t max_size, Budget budget)
      : cse_(cse), trig_(trig), max_size_(max_size), budget_(budget) {}
  GiNaC::ex keep(const GiNaC::ex& e);
  /// `e` expanded, within the budget.
  GiNaC::ex expand(const GiNaC::ex& e);

  bool cse_, trig_;
  std::size_t max_size_;  // 0: unbounded
  Budget budget_;
  double expanded_ = 0;  // terms expanded so far, bounded as expanded_terms bounds them
  Recorder recorder_;
};

/// Forward-mode derivative of the outputs: `seeds` maps each input symbol to its derivative
/// (e.g. q_i -> qd_i for a time derivative, q_j -> 1 for d/dq_j). Each derivative of a
/// temporary goes through policy.record, so with CSE the temporaries of the derivative are
/// recorded after those of `p`, which the policy must already hold.
std::vector<GiNaC::ex> differentiate(const Program& p, const GiNaC::exmap& seeds, Policy& policy);

}  // namespace dhgen
