#include "latex.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <sstream>

#include "kernel_abi.h"
#include "simplify.hpp"
#include "version.hpp"

namespace dhgen {

using GiNaC::ex;

namespace {

/// The summaries of the kernel table (templates/abi/kernel_abi.h) typeset; a kernel without one
/// here fails to compile.
namespace summary {
constexpr const char* fk = "end point position (3) and orientation ($3 \\times 3$)";
constexpr const char* frames = "every DH frame: position (3) and rotation ($3 \\times 3$)";
constexpr const char* jacobian =
    "task-row Jacobian: $\\partial u / \\partial q$, angular rows of $J^{\\mathrm{geo}}$";
constexpr const char* jacobian_geometric = "geometric Jacobian $[v;\\, \\omega]$ of the end point";
constexpr const char* jacobian_dot = "time derivative $\\dot J$ of the task-row Jacobian";
constexpr const char* mass_matrix = "joint-space inertia matrix $M(q)$";
constexpr const char* coriolis = "Coriolis matrix $C(q, \\dot q)$, Christoffel form";
constexpr const char* gravity = "gravity torque $g(q) = \\partial V / \\partial q$";
constexpr const char* inverse_dynamics =
    "$\\tau = M \\ddot q + C \\dot q + g + \\tau_f$ (Newton--Euler, rotor inertia, friction)";
constexpr const char* kinetic_energy = "kinetic energy $T$ (links and rotors)";
constexpr const char* potential_energy = "potential energy $V$";
constexpr const char* friction = "joint friction $\\tau_f = G^2 B \\dot q + |G|\\, T_c(\\dot q)$";
constexpr const char* forward_dynamics =
    "$\\ddot q = M^{-1} (\\tau - C \\dot q - g - \\tau_f)$, $\\tau$ passed in the $\\ddot q$ "
    "argument";
constexpr const char* mass_matrix_inverse = "inverse mass matrix $M(q)^{-1}$";
constexpr const char* inverse_dynamics_derivatives =
    "$[\\partial \\tau / \\partial q,\\ \\partial \\tau / \\partial \\dot q]$, $n \\times 2n$ "
    "($\\partial \\tau / \\partial \\ddot q = M$)";
constexpr const char* regressor =
    "inertial-parameter regressor: $\\tau = Y \\pi$ (docs/methods.md, \\S 8)";
constexpr const char* regressor_base =
    "base-parameter regressor: $\\tau = Y_b \\pi_b$ (docs/methods.md, \\S 8)";
constexpr const char* jacobian_hessian =
    "$\\partial J / \\partial q_k$ for $k = 1 \\ldots n$ side by side, $m \\times n^2$";
constexpr const char* manipulability_gradient =
    "$\\partial w / \\partial q$ of $w = \\sqrt{\\det(J J^T)}$ (docs/methods.md, \\S 3)";
}  // namespace summary

const std::map<std::string, const char*>& summaries() {
#define DHGEN_TEX_SUMMARY(name, ...) {#name, summary::name},
  static const std::map<std::string, const char*> table = {DHGEN_KERNELS(DHGEN_TEX_SUMMARY)};
#undef DHGEN_TEX_SUMMARY
  return table;
}

bool is_greek(const std::string& word) {
  static const char* const letters[] = {
      "alpha", "beta",    "gamma",  "delta", "epsilon", "zeta",  "eta",   "theta",
      "iota",  "kappa",   "lambda", "mu",    "nu",      "xi",    "rho",   "sigma",
      "tau",   "upsilon", "phi",    "chi",   "psi",     "omega", "Gamma", "Delta",
      "Theta", "Lambda",  "Xi",     "Sigma", "Upsilon", "Phi",   "Psi",   "Omega"};
  return std::find(std::begin(letters), std::end(letters), word) != std::end(letters);
}

/// How wide `tex` (math) prints, in characters of a variable's width: commands and braces
/// print as nothing or as their glyphs, a binary operator with its spaces.
double visible_width(const std::string& tex) {
  double width = 0;
  int script = 0;  // depth of sub- and superscripts, which print smaller
  std::vector<bool> script_group;
  bool pending_script = false;
  for (std::size_t i = 0; i < tex.size(); ++i) {
    const char c = tex[i];
    const double scale = script > 0 ? 0.7 : 1.0;
    if (c == '\\') {
      std::size_t end = i + 1;
      while (end < tex.size() && std::isalpha(static_cast<unsigned char>(tex[end]))) ++end;
      const std::string command = tex.substr(i + 1, end - i - 1);
      if (command == "sin" || command == "cos" || command == "tanh" || command == "sgn")
        width += scale * static_cast<double>(command.size());
      else if (command == "quad")
        width += 2;
      else if (command != "dot" && command != "ddot" && command != "frac" && command != "left" &&
               command != "right" && command != "operatorname" && command != "mathrm")
        width += scale;
      i = std::max(i, end - 1);
    } else if (c == '_' || c == '^') {
      pending_script = true;
    } else if (c == '{') {
      script_group.push_back(pending_script);
      if (pending_script) ++script;
      pending_script = false;
    } else if (c == '}') {
      if (!script_group.empty()) {
        if (script_group.back()) --script;
        script_group.pop_back();
      }
    } else if (c == '+' || c == '-' || c == '=') {
      width += script > 0 ? 0.7 : 2.5;
    } else if (c != ' ') {
      width += pending_script ? 0.7 : scale;
      pending_script = false;
    }
  }
  return width;
}

/// Widest a row's right-hand side may print (the page is 17.5 cm wide: about 100 characters
/// of 10 pt mathematics, less the indent and the entry's name).
constexpr double row_width = 82;
/// Rows of one align environment: TeX sets each one whole, twice (measuring, then setting),
/// so a program of hundreds of temporaries is written as several.
constexpr std::size_t rows_per_align = 40;

/// One kernel's equations: temporaries t_k (none for a closed form), then every output; an
/// output equal to an earlier one (M_{2,1} = M_{1,2}) is written as that one. Values are
/// written with their angle sums contracted (simplify.hpp).
void latex_kernel(std::ostream& os, const KernelProgram& k, NameMap names) {
  std::vector<std::vector<std::string>> equations;  // each: its rows
  const auto equation = [&](const std::string& name, std::vector<std::string> rows) {
    rows[0] = name + " " + rows[0];
    equations.push_back(std::move(rows));
  };
  for (std::size_t i = 0; i < k.program.temps.size(); ++i) {
    const Temp& t = k.program.temps[i];
    const std::string name = "t_{" + std::to_string(i) + "}";
    equation(name, tex_rows(contract_angle_sums(t.value), names));
    names[t.name] = name;
  }
  const auto& outputs = k.program.outputs;
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const bool number = GiNaC::is_a<GiNaC::numeric>(outputs[i]);
    const auto same = std::find_if(outputs.begin(), outputs.begin() + i,
                                   [&](const GiNaC::ex& o) { return o.is_equal(outputs[i]); });
    if (!number && same != outputs.begin() + i)
      equation(entry_name(k, i), {"&= " + entry_name(k, same - outputs.begin())});
    else
      equation(entry_name(k, i), tex_rows(contract_angle_sums(outputs[i]), names));
  }
  // Environments of at most rows_per_align rows (an equation longer than that alone), each
  // equation's rows together.
  std::size_t start = 0;
  while (start < equations.size()) {
    std::size_t end = start, rows = 0;
    while (end < equations.size() &&
           (end == start || rows + equations[end].size() <= rows_per_align))
      rows += equations[end++].size();
    os << "\\begin{align*}\n";
    for (std::size_t e = start; e < end; ++e)
      for (std::size_t r = 0; r < equations[e].size(); ++r) {
        const bool last = e + 1 == end && r + 1 == equations[e].size();
        os << equations[e][r] << (last ? "\n" : " \\\\\n");
      }
    os << "\\end{align*}\n";
    start = end;
  }
}

}  // namespace

std::string tex_parameter_name(const std::string& name) {
  // letters, digits, then after an underscore anything (an identifier: [A-Za-z_][A-Za-z0-9_]*).
  std::size_t i = 0;
  while (i < name.size() && std::isalpha(static_cast<unsigned char>(name[i]))) ++i;
  const std::string letters = name.substr(0, i);
  const std::size_t digits_start = i;
  while (i < name.size() && std::isdigit(static_cast<unsigned char>(name[i]))) ++i;
  const std::string digits = name.substr(digits_start, i - digits_start);
  std::string rest = i < name.size() && name[i] == '_' ? name.substr(i + 1) : name.substr(i);
  const bool tail_ok = i == name.size() || name[i] == '_';
  std::replace(rest.begin(), rest.end(), '_', ',');
  if (letters.empty() || !tail_ok) return "\\mathrm{" + tex_text(name) + "}";
  std::string base, extra;
  if (is_greek(letters)) {
    base = "\\" + letters;
  } else if (letters.size() <= 3) {
    base = letters.substr(0, 1);
    extra = letters.substr(1);
  } else {
    base = "\\mathrm{" + letters + "}";
  }
  std::string subscript;
  for (const std::string& part : {extra, digits, rest})
    if (!part.empty()) subscript += (subscript.empty() ? "" : ",") + part;
  return subscript.empty() ? base : base + "_{" + subscript + "}";
}

NameMap tex_names(const Chain& chain) {
  NameMap names;
  const auto name_all = [&](const std::vector<GiNaC::symbol>& symbols, const std::string& tex) {
    for (std::size_t i = 0; i < symbols.size(); ++i)
      names[symbols[i]] = tex + "_{" + std::to_string(i + 1) + "}";
  };
  name_all(chain.in.q, "q");
  name_all(chain.in.qd, "\\dot q");
  name_all(chain.in.qdd, "\\ddot q");
  for (const auto& p : chain.in.params) names[p] = tex_parameter_name(p.get_name());
  return names;
}

std::string tex_text(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '\\': out += "\\textbackslash{}"; break;
      case '~': out += "\\textasciitilde{}"; break;
      case '^': out += "\\textasciicircum{}"; break;
      case '<': out += "\\textless{}"; break;
      case '>': out += "\\textgreater{}"; break;
      case '|': out += "\\textbar{}"; break;
      case '#':
      case '$':
      case '%':
      case '&':
      case '_':
      case '{':
      case '}': out += std::string("\\") + c; break;
      default: out += c;
    }
  }
  return out;
}

const char* tex_summary(const std::string& name) { return summaries().at(name); }

std::string entry_name(const KernelProgram& k, std::size_t i) {
  if (k.rows * k.cols == 1) return k.tex;
  const std::string index =
      k.cols == 1 ? std::to_string(i + 1)
                  : std::to_string(i % k.rows + 1) + "," + std::to_string(i / k.rows + 1);
  // A symbol with a subscript of its own (\tau_f, Y_b): merged with a vector's index
  // (\tau_{f,1}), parenthesised before a matrix's ((Y_b)_{1,2}).
  const std::size_t underscore = k.tex.rfind('_');
  if (underscore == std::string::npos) return k.tex + "_{" + index + "}";
  if (k.cols != 1) return "(" + k.tex + ")_{" + index + "}";
  std::string own = k.tex.substr(underscore + 1);
  if (own.size() > 1 && own.front() == '{' && own.back() == '}')
    own = own.substr(1, own.size() - 2);
  return k.tex.substr(0, underscore) + "_{" + own + "," + index + "}";
}

std::vector<std::string> tex_rows(const ex& value, const NameMap& names) {
  Printer printer(names, Syntax::latex);
  const std::vector<Printer::Term> terms = printer.print_terms(value);
  std::vector<std::string> rows = {"&= " + std::string(terms[0].negative ? "-" : "") +
                                   terms[0].text};
  double width = visible_width(terms[0].text);
  for (std::size_t i = 1; i < terms.size(); ++i) {
    const std::string piece = (terms[i].negative ? "- " : "+ ") + terms[i].text;
    const double w = visible_width(piece);
    if (width + w > row_width) {
      rows.push_back("&\\quad {} " + piece);
      width = 2 + w;
    } else {
      rows.back() += " " + piece;
      width += w;
    }
  }
  return rows;
}

std::string latex_document(const Model& model, const Chain& chain,
                           const std::vector<KernelProgram>& kernels, const std::string& source,
                           std::size_t closed_form_limit, std::vector<std::string>& notes) {
  const ClosedForms closed = derive_closed_forms(chain, closed_form_limit);
  const NameMap names = tex_names(chain);
  std::ostringstream os;
  os << "% " << model.name << ": closed forms generated by dhgen " << generator_version()
     << " from " << source << " (sha256 " << model.sha256 << "). Do not edit.\n"
     << "\\documentclass[fleqn]{article}\n\\usepackage{amsmath}\n\\usepackage[margin=2cm]{geometry}"
        "\n"
     << "\\setlength{\\mathindent}{2em}\n\\allowdisplaybreaks\n\\begin{document}\n\\section*{"
     << tex_text(model.name) << "}\n"
     << "$q_i$: joint variables, $\\dot q_i$ and $\\ddot q_i$ their rates (joints numbered from "
        "1); sines and cosines written out ($\\sin q_1$, $\\cos(q_1 + q_2)$); $t_k$: "
        "intermediate quantities. Matrix entries are indexed (row, column) from 1, vectors "
        "from 1 (\\texttt{fk} and \\texttt{frames} as the kernels lay them out: position, "
        "then the rotation by columns). Numbers in SI units.\n";
  if (!model.parameters.empty()) {
    os << "\n\\noindent Parameters (the model file's values):";
    for (std::size_t i = 0; i < model.parameters.size(); ++i) {
      const Parameter& p = model.parameters[i];
      os << (i ? ", " : " ") << "$" << tex_parameter_name(p.name) << " = "
         << Printer({}, Syntax::latex).print(GiNaC::numeric(double_literal(p.value).c_str()))
         << "$";
    }
    os << ".\n";
  }
  for (const KernelProgram& k : kernels) {
    os << "\\subsection*{\\texttt{" << tex_text(k.name) << "}: " << tex_summary(k.name) << "}\n";
    const auto found = std::find_if(closed.kernels.begin(), closed.kernels.end(),
                                    [&](const KernelProgram& c) { return c.name == k.name; });
    if (found != closed.kernels.end()) {
      latex_kernel(os, *found, names);
      continue;
    }
    const std::string note = "the closed forms of " + k.name + " exceed " +
                             std::to_string(closed_form_limit) +
                             " expression nodes; written as the program of intermediate quantities";
    notes.push_back(note);
    os << "\\emph{The closed forms exceed " << closed_form_limit
       << " expression nodes: the program of intermediate quantities $t_k$ follows.}\n";
    latex_kernel(os, k, names);
  }
  os << "\\end{document}\n";
  return os.str();
}

}  // namespace dhgen
