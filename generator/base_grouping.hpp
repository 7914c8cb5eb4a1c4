// The base parameters written exactly (docs/methods.md §8): Khalil & Bennis's grouping rules
// applied to a chain whose standard inertial parameters are symbols, so that each grouped
// parameter is a linear combination of standard ones with coefficients exact in the DH values
// and in the named model parameters; the numeric rank test (base_parameters.hpp) then decides
// which of the grouped parameters the torques determine.
#pragma once

#include <ginac/ginac.h>

#include <string>
#include <vector>

#include "base_parameters.hpp"
#include "chain.hpp"

namespace dhgen {

/// Why a standard parameter leads no base parameter.
enum class Removal {
  none,       // it leads one
  rules,      // grouped into others by the rules (exact)
  no_effect,  // left by the rules, but its column of the symbolic regressor is exactly zero
  numeric,    // left by the rules and dependent (or zero) for the numeric rank test only
};

struct BaseGrouping {
  /// The QR's columns, rank and condition number; `map` holds the exact coefficients at the
  /// model file's parameter values, plus the numeric ones where the rules do not reach.
  BaseParameters base;
  int rules_count = 0;           // grouped parameters the rules leave (non-zero ones)
  std::vector<Removal> removal;  // per standard parameter
  std::vector<GiNaC::ex> exact;  // per base parameter: its exact part, linear in `standard`
  Eigen::MatrixXd numeric;       // b x 10 n: the part the QR adds (dependent parameters it found)
  std::vector<GiNaC::symbol> standard;  // m1, mx1, ..., Izz_n (standard_parameter_names)
  bool rules_apply = true;  // false: the rules disagree with the QR, everything is numeric
  /// Base parameter i written out, e.g. "mx2 + 0.4318 (m3 + m4 + m5 + m6)"; the QR's part, if
  /// any, follows in brackets with 6 significant digits: "... + [QR: 0.5 Ixx1]".
  std::vector<std::string> sums;
};

/// The standard parameters removed for `why`, by name.
std::vector<std::string> removed_names(const BaseGrouping& g, Removal why);

/// The grouped parameters of the rules (chain.hpp, grouped_chain) on symbols: per standard
/// parameter, the grouped parameter it leads as a linear combination of `standard`, or 0 when
/// the rules group it into others.
std::vector<GiNaC::ex> grouped_parameters(const Chain& chain,
                                          const std::vector<GiNaC::symbol>& standard);

/// The base parameters of `chain`: numerically (chain_base_parameters) and as the rules group
/// them.
BaseGrouping base_grouping(const Chain& chain);

/// A linear combination of `standard` as base_grouping writes it: the leading parameter first,
/// the terms that share a coefficient together, exact numbers as decimals (p/q where they have
/// none), named parameters by name (params.NAME when a standard name is taken).
std::string written_sum(const GiNaC::ex& sum, const std::vector<GiNaC::symbol>& standard,
                        const std::vector<GiNaC::symbol>& params);

}  // namespace dhgen
