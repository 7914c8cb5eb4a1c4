// Printing: straight-line programs as C++ statements, with their operation counts.
//
// The printed text and the counts come from one walk over each expression, so the counts in
// the generated comments are exactly what the compiler is given. Operands are printed in a
// fixed order (sorted by their text), so the output does not depend on GiNaC's internal
// ordering of terms.
#pragma once

#include <ginac/ginac.h>

#include <map>
#include <string>
#include <vector>

#include "program.hpp"

namespace dhgen {

/// Floating-point operation counts of printed code.
struct OpCount {
  int mul = 0;    // multiplications and divisions
  int add = 0;    // additions and subtractions
  int calls = 0;  // sin, cos, sqrt, pow
  OpCount& operator+=(const OpCount& o);
  int flops() const { return mul + add; }
};

using NameMap = std::map<GiNaC::ex, std::string, GiNaC::ex_is_less>;

/// Prints GiNaC expressions as C++; symbols and sin/cos calls must be named in `names`.
class Printer {
 public:
  explicit Printer(const NameMap& names) : names_(names) {}
  /// C++ text of `e`; its operations are added to ops().
  std::string print(const GiNaC::ex& e);
  /// The same without the parentheses around a top-level sum.
  std::string statement(const GiNaC::ex& e);
  const OpCount& ops() const { return ops_; }

 private:
  std::string print_add(const GiNaC::ex& e);
  std::string print_mul(const GiNaC::ex& e);
  std::string print_power(const GiNaC::ex& e);
  std::string factor(const GiNaC::ex& e);  // parenthesised where a product needs it

  const NameMap& names_;
  OpCount ops_;
};

/// Shortest decimal text that reads back as the same double ("0.4318", "1.0", "-2.5e-05").
std::string double_literal(double value);

/// A kernel's program as C++ statements: the sin/cos preamble, the temporaries, the
/// assignments to out[0..]. `inputs` names the input symbols ("q[0]", "p[1]", ...).
struct PrintedKernel {
  std::vector<std::string> lines;
  OpCount ops;
};
PrintedKernel print_kernel(const Program& program, const NameMap& inputs,
                           const std::vector<GiNaC::symbol>& joint_angles);

}  // namespace dhgen
