// Printing: expressions as C++, JavaScript, LaTeX or plain text (printer.cpp; the text in
// printer_text.cpp), straight-line programs as C++ statements with their operation counts
// (printer_kernel.cpp).
//
// Parentheses come from operator precedence, not from scanning text: a sum inside a product
// is parenthesised, a power written out as a product (x*x) or a reciprocal keeps its own
// parentheses inside a product (they decide the order of evaluation), nothing else is. The
// printed text and the counts come from one walk over each expression, so the counts in the
// generated comments are exactly what the compiler is given. Operands are printed in a
// fixed order (sorted by their text), because GiNaC orders them by hash values that change
// from run to run (they mix in the address of each class's type name).
#pragma once

#include <ginac/ginac.h>

#include <map>
#include <set>
#include <string>
#include <utility>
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

/// C++ (std::sin), JavaScript (Math.sin: the same arithmetic, for `dhgen view`), LaTeX, or
/// plain text (the base parameters' sums of `dhgen generate`: "2 l1 l2", "l1^2", "sqrt(2)",
/// exact numbers as decimals or p/q).
enum class Syntax { cpp, javascript, latex, text };

/// Prints GiNaC expressions. In C++, symbols and sin/cos calls must be named in `names`; in
/// LaTeX, symbols must be named and sin/cos are printed as \sin q_{1} (of a symbol),
/// \sin(q_{1} + q_{2}) (of anything else), \sin^{2} q_{1}; a product's factors read as papers
/// write them: number, parameters, joint variables and rates, sums, sines and cosines. In text,
/// an unnamed symbol is written by its own name, constants stay exact (pi, sqrt(2), 1/3: a
/// decimal where it has a finite one, a float with 6 significant digits), products are
/// written with spaces (number first), powers with ^ and calls by name; nothing is counted.
class Printer {
 public:
  explicit Printer(const NameMap& names, Syntax syntax = Syntax::cpp)
      : names_(names), syntax_(syntax) {}
  /// Text of `e` as a whole expression; its operations are added to ops().
  std::string print(const GiNaC::ex& e) { return node(e).text; }
  /// The terms of `e` (one unless it is a sum), each as the text of its magnitude and its
  /// sign, in the order print(e) writes them: where a long sum may break across lines.
  struct Term {
    std::string text;
    bool negative;
  };
  std::vector<Term> print_terms(const GiNaC::ex& e);
  /// Text of `e` as a factor of a product: in parentheses where the syntax needs them there.
  std::string print_factor(const GiNaC::ex& e) { return factor(e); }
  const OpCount& ops() const { return ops_; }
  /// The named expressions (inputs, temporaries, sines) that the text printed so far reads;
  /// take_reads() also forgets them, so that the next statements are counted apart.
  using ExSet = std::set<GiNaC::ex, GiNaC::ex_is_less>;
  const ExSet& reads() const { return reads_; }
  ExSet take_reads() { return std::exchange(reads_, {}); }

 private:
  // How tightly a printed node binds: a sum (or a negated term), a product, a grouped
  // product (x*x, 1.0/x: a unit of evaluation), an atom (name, number, call).
  enum Precedence { sum, product, grouped, atom };
  struct Text {
    std::string text;
    Precedence precedence;
  };
  Text node(const GiNaC::ex& e);
  Text print_add(const GiNaC::ex& e);
  Text print_mul(const GiNaC::ex& e);
  Text print_power(const GiNaC::ex& e);
  Text print_call(const GiNaC::ex& e);
  Text print_pivot_inverse(const GiNaC::ex& e);
  Text text_node(const GiNaC::ex& e);  // Syntax::text (printer_text.cpp)
  Text text_add(const GiNaC::ex& e);
  Text text_mul(const GiNaC::ex& e);
  Text text_power(const GiNaC::ex& e);
  std::string number(const GiNaC::ex& value) const;
  bool code() const { return syntax_ == Syntax::cpp || syntax_ == Syntax::javascript; }
  // "std::sin(" or "Math.sin(": the opening of a call of a function of <cmath>.
  std::string call(const char* function) const {
    return (syntax_ == Syntax::javascript ? "Math." : "std::") + std::string(function) + "(";
  }
  // "dhgen::lanes::sqrt(" (templates/abi/kernel_batch.h: one state, or a batch's lanes) or
  // JavaScript's "Math.sqrt(".
  std::string lane_call(const char* function) const {
    return syntax_ == Syntax::javascript ? call(function)
                                         : "dhgen::lanes::" + std::string(function) + "(";
  }
  std::string factor(const GiNaC::ex& e);  // parenthesised unless an atom
  // Where factor `f` (printed as `text`) goes in a LaTeX product, smallest first.
  static int latex_rank(const GiNaC::ex& f, const std::string& text);

  const NameMap& names_;
  Syntax syntax_;
  OpCount ops_;
  ExSet reads_;
};

/// Whether the text of `e` in Syntax::text leads with a minus: a negative number, or a product
/// with a negative number among its factors.
bool is_negative(const GiNaC::ex& e);

/// Shortest decimal text that reads back as the same double ("0.4318", "1.0", "-2.5e-05").
std::string double_literal(double value);

/// A kernel's program as C++ statements. Its sines and cosines come in two arrays, sin_a
/// and cos_a, one entry per distinct angle (a joint angle, a sum of them, with its offset) in a
/// fixed order; the entry points fill them, from q (all at once: templates/abi/kernel_sincos.h) or
/// from the caller's sines and cosines of the joint angles (`from_sincos`). The body names the
/// entries it uses, then holds the temporaries and the assignments to out[0..]; of a matrix
/// (`rows` and the number of columns both above 1) each commented with the entry it is, as
/// `matrix_name(row, col)` (0-based, as Eigen indexes). `inputs` names the input symbols
/// ("q[0]", "p[1]", ...). The counts are those of the body and of the angles from q, a sine
/// or cosine the body uses counting as one call.
///
/// A program of more than `max_part_temps` temporaries is split into parts of `part_temps`
/// (docs/benchmarks.md, Scaling): a compiler's register allocation grows faster than linearly
/// with the length of one straight-line function (a 20-joint Coriolis matrix, ~30,000
/// temporaries in one function, took GCC minutes at -O2), and with parts of a bounded size it
/// grows linearly. The kernel's `lines` then declare `double v[shared]`, the values the parts
/// share (the sines and cosines, and each temporary that a later part reads, in slots reused
/// once their last reader is done), and copy the sines and cosines from sin_a and cos_a; each
/// part is a function of the inputs, v and out that computes its temporaries (the last one also
/// the outputs), and the caller emits the calls. The arithmetic, and so every value, is the same
/// either way.
///
/// What the printed statements read decides which parameters of the emitted functions are
/// named (emit.cpp): a parameter that no statement reads is left unnamed, so that the
/// generated code compiles without -Wunused-parameter warnings.
struct PrintedPart {
  std::vector<std::string> lines;
  std::set<GiNaC::ex, GiNaC::ex_is_less> symbols;  // the inputs its statements read
};
struct PrintedKernel {
  std::vector<std::string> angles;       // each angle from q ("q[1] + q[2]")
  std::vector<std::string> from_sincos;  // statements setting sin_a[i], cos_a[i] from sin_q, cos_q
  // "sin" or "cos" when the kernel has one angle and uses only that function of it: one libm
  // call is then faster than a block of both (docs/benchmarks.md, Sines and cosines).
  std::string only_function;
  std::vector<std::string> lines;                 // the body
  std::set<GiNaC::ex, GiNaC::ex_is_less> reads;   // the inputs the body (and its parts) reads
  bool reads_sin_a = false, reads_cos_a = false;  // the body reads sin_a, cos_a
  // The inputs that the entry points' angles (from q, and from sin_q and cos_q) read, and
  // whether from_sincos reads sin_q and cos_q.
  std::set<GiNaC::ex, GiNaC::ex_is_less> angle_reads;
  bool reads_sin_q = false;
  int angle_calls = 0;  // of ops.calls, the sines and cosines of the angles (entry points)
  OpCount ops;
  std::vector<PrintedPart> parts;  // empty unless split
  std::size_t shared = 0;          // size of v when split
};
struct PartSizes {
  std::size_t max_part_temps = 4000;  // above this many temporaries a kernel is split
  std::size_t part_temps = 1000;      // temporaries per part
};
PrintedKernel print_kernel(const Program& program, const NameMap& inputs,
                           const std::vector<GiNaC::symbol>& joint_angles, int rows = 1,
                           const std::string& matrix_name = "out", PartSizes sizes = {});
/// The operation count print_kernel gives `program`, whatever its inputs are named.
OpCount operation_count(const Program& program, const std::vector<GiNaC::symbol>& joint_angles);

}  // namespace dhgen
