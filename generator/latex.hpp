// The LaTeX document of `dhgen generate --latex`: every kernel as closed forms per entry, or
// as the program of intermediate quantities where those outgrow a size limit
// (docs/design.md, Stages of the generator). A document pdflatex compiles as it stands
// (amsmath and geometry), written as a paper's appendix would be: names with their
// subscripts (l_1, I_{zz,3}, \tau_{f,1}), products in the order number, parameters, rates,
// sines and cosines, angle sums contracted (cos(q_1 + q_2)), long sums broken across lines.
#pragma once

#include <string>
#include <vector>

#include "chain.hpp"
#include "derive.hpp"
#include "model.hpp"
#include "printer.hpp"

namespace dhgen {

/// A model parameter's name as LaTeX: a letter with what follows as its subscript (l1 as
/// l_{1}, Izz3 as I_{zz,3}, lc_2 as l_{c,2}), a Greek letter's name as the letter (alpha1 as
/// \alpha_{1}), a longer word upright (\mathrm{payload}).
std::string tex_parameter_name(const std::string& name);

/// The LaTeX names of the chain's inputs: q_{1}, \dot q_{1}, \ddot q_{1}, the parameters as
/// tex_parameter_name gives them.
NameMap tex_names(const Chain& chain);

/// `text` with TeX's special characters escaped, for text mode (section titles, the model's
/// description).
std::string tex_text(const std::string& text);

/// The kernel `name`'s summary as LaTeX (the kernel table's summary line typeset).
const char* tex_summary(const std::string& name);

/// The name of output i of `k` (column-major, 1-based): M_{2,1}, g_{2}, \tau_{f,2}, T.
std::string entry_name(const KernelProgram& k, std::size_t i);

/// The right-hand side `value` as the rows of an align environment: "&= a + b" and, where the
/// sum is longer than a line, rows "&\quad {} + c" that continue it.
std::vector<std::string> tex_rows(const GiNaC::ex& value, const NameMap& names);

/// The document: `source` names the model file in its banner; kernels whose closed forms
/// have a value above `closed_form_limit` nodes are written as `kernels`' programs and named
/// in `notes`.
std::string latex_document(const Model& model, const Chain& chain,
                           const std::vector<KernelProgram>& kernels, const std::string& source,
                           std::size_t closed_form_limit, std::vector<std::string>& notes);

}  // namespace dhgen
