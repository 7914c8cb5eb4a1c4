#include "emit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <kainjow/mustache.hpp>
#include <optional>
#include <regex>
#include <set>
#include <sstream>

#include "base_grouping.hpp"
#include "chain.hpp"
#include "derive.hpp"
#include "files.hpp"
#include "kernel_sources.hpp"
#include "version.hpp"

namespace dhgen {

const char* embedded_template(const std::string& name);  // embedded_templates.cpp

using GiNaC::ex;
namespace mu = kainjow::mustache;

namespace {

/// The symbols a program reads, collected once (a kernel of n joints has O(n^3) temporaries).
std::set<ex, GiNaC::ex_is_less> symbols_used(const Program& p) {
  std::set<ex, GiNaC::ex_is_less> used;
  for (const Temp& t : p.temps) used.merge(symbols_of(t.value));
  for (const ex& o : p.outputs) used.merge(symbols_of(o));
  return used;
}

bool uses_any(const std::set<ex, GiNaC::ex_is_less>& used,
              const std::vector<GiNaC::symbol>& symbols) {
  for (const auto& s : symbols)
    if (used.count(s)) return true;
  return false;
}

/// Argument lists of one kernel's functions: the raw entry point's declaration and definition
/// (unused inputs unnamed), the same of the entry point from sines and cosines, of the body
/// the two share (when the kernel has angles) and the calls of the body; the Eigen wrapper's;
/// the ABI wrappers'.
struct Signature {
  std::string raw, definition, sincos_raw, sincos_definition, body_definition, body_call, call;
  std::string eigen, eigen_call, abi_definition, abi_call, abi_sincos_definition, abi_sincos_call;
  bool uses_params = false;  // the body reads p (and so the entry points substitute the defaults)
};

Signature signature(const KernelProgram& k, const Chain& chain, bool has_angles) {
  const std::set<ex, GiNaC::ex_is_less> p = symbols_used(k.program);
  struct Arg {
    std::string name;
    bool present, used;
  };
  const Arg q = {"q", true, uses_any(p, chain.in.q)}, qd = {"qd", k.uses_qd, uses_any(p, chain.in.qd)},
            qdd = {"qdd", k.uses_qdd, uses_any(p, chain.in.qdd)},
            params = {"p", true, uses_any(p, chain.in.params)};
  // A function's parameters, the unused ones unnamed (`used` false: only passed on).
  const auto list = [](const std::vector<Arg>& args, bool named, bool unused_named) {
    std::string out;
    for (const Arg& a : args)
      if (a.present)
        out += !named ? a.name + ", "
                      : "const double* " +
                            (a.used || unused_named ? a.name : "/*" + a.name + "*/") + ", ";
    return out;
  };
  const Arg sin_q = {"sin_q", true, has_angles}, cos_q = {"cos_q", true, has_angles};
  const Arg sin_a = {"sin_a", true, true}, cos_a = {"cos_a", true, true};
  const std::vector<Arg> plain = {q, qd, qdd, params}, from_sincos = {q, sin_q, cos_q, qd, qdd, params},
                         body = {q, sin_a, cos_a, qd, qdd, params};
  Signature s;
  s.uses_params = params.used;
  s.raw = list(plain, true, true) + "double* out";
  s.definition = list(plain, true, has_angles) + "double* out";
  s.sincos_raw = list(from_sincos, true, true) + "double* out";
  // The entry point from sines and cosines passes every input on; without angles it forwards.
  std::vector<Arg> passed = from_sincos;
  for (Arg& a : passed) a.used = a.used || (a.name != "sin_q" && a.name != "cos_q");
  s.sincos_definition = list(passed, true, false) + "double* out";
  s.body_definition = list(body, true, false) + "double* out";
  s.body_call = list(body, false, true) + "out";
  s.call = list(plain, false, true) + "out";
  s.abi_call = s.call;
  s.abi_sincos_call = list(from_sincos, false, true) + "out";
  for (const Arg& a : {q, qd, qdd}) {
    if (!a.present) continue;
    s.eigen += "const Eigen::Matrix<double, dof, 1>& " + a.name + ", ";
    s.eigen_call += a.name + ".data(), ";
  }
  for (const Arg& a : from_sincos) {
    const std::string arg = "const double* " + (a.present ? a.name : "") + ", ";
    s.abi_sincos_definition += arg;
    if (a.name != "sin_q" && a.name != "cos_q") s.abi_definition += arg;
  }
  s.abi_definition += "double* out";
  s.abi_sincos_definition += "double* out";
  return s;
}

std::string render(const char* name, const mu::data& data) {
  mu::mustache tmpl{std::string(embedded_template(name))};
  if (!tmpl.is_valid()) throw std::logic_error(std::string(name) + ": " + tmpl.error_message());
  return tmpl.render(data);
}

/// The functions of a split kernel (printer.hpp, PrintedKernel), each taking the inputs the
/// kernel's lines read (unnamed where the part does not), v and out; appends their calls to the
/// kernel's lines (the body's, when the kernel has angles).
mu::data parts(const KernelProgram& k, const Chain& chain, const Signature& s,
               PrintedKernel& printed) {
  mu::data list{mu::data::type::list};
  const std::string& enclosing = printed.angles.empty() ? s.definition : s.body_definition;
  const std::pair<const char*, const std::vector<GiNaC::symbol>*> inputs[] = {
      {"q", &chain.in.q}, {"qd", &chain.in.qd}, {"qdd", &chain.in.qdd}, {"p", &chain.in.params}};
  for (std::size_t i = 0; i < printed.parts.size(); ++i) {
    const PrintedPart& part = printed.parts[i];
    const std::string name = k.name + "_part" + std::to_string(i);
    std::string definition, call;
    for (const auto& [input, symbols] : inputs) {
      if (enclosing.find("const double* " + std::string(input) + ",") == std::string::npos)
        continue;
      const bool used = uses_any(part.symbols, *symbols);
      definition +=
          "const double* " + (used ? std::string(input) : "/*" + std::string(input) + "*/") + ", ";
      call += std::string(input) + ", ";
    }
    const bool last = i + 1 == printed.parts.size();  // the one that writes the outputs
    definition += last ? "double* v, double* out" : "double* v, double* /*out*/";
    call += "v, out";
    mu::data pd;
    pd.set("name", name);
    pd.set("kernel", k.name);
    pd.set("definition", definition);
    pd.set("index", std::to_string(i + 1));
    pd.set("count", std::to_string(printed.parts.size()));
    mu::data lines{mu::data::type::list};
    for (const std::string& line : part.lines) lines.push_back(mu::data(line));
    pd.set("lines", lines);
    list.push_back(mu::data(render("kernel_part.cpp.mustache", pd)));
    printed.lines.push_back(name + "(" + call + ");");
  }
  return list;
}

NameMap input_names(const Chain& chain) {
  NameMap names;
  const auto name_all = [&](const std::vector<GiNaC::symbol>& symbols, const std::string& array) {
    for (std::size_t i = 0; i < symbols.size(); ++i)
      names[symbols[i]] = array + "[" + std::to_string(i) + "]";
  };
  name_all(chain.in.q, "q");
  name_all(chain.in.qd, "qd");
  name_all(chain.in.qdd, "qdd");
  name_all(chain.in.params, "p");
  return names;
}

/// Code point of the UTF-8 sequence at text[i] (advancing i past it), or nullopt for a byte
/// that does not start a valid, shortest-form sequence (i then advances by one).
std::optional<char32_t> next_code_point(const std::string& text, std::size_t& i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  const int length = lead < 0x80         ? 1
                     : lead >> 5 == 0x6  ? 2
                     : lead >> 4 == 0xE  ? 3
                     : lead >> 3 == 0x1E ? 4
                                         : 0;
  if (length == 0 || i + length > text.size()) return ++i, std::nullopt;
  char32_t c = length == 1 ? lead : lead & (0x7F >> length);
  for (int k = 1; k < length; ++k) {
    if (byte(i + k) >> 6 != 0x2) return ++i, std::nullopt;
    c = c << 6 | (byte(i + k) & 0x3F);
  }
  const char32_t shortest[] = {0, 0, 0x80, 0x800, 0x10000};
  if (c < shortest[length] || c > 0x10FFFF || (c >= 0xD800 && c <= 0xDFFF))
    return ++i, std::nullopt;
  i += length;
  return c;
}

/// `text` as printable ASCII, for the comments of generated files: every other character, and
/// a backslash (which would continue a `//` comment onto the next line), becomes <U+XXXX>; a
/// byte that is not UTF-8 becomes <0xNN>. A file name or description can then neither end
/// a comment (LF, CR, U+2028, U+2029) nor make the code read differently from how it
/// compiles (the bidirectional controls U+202A-202E and U+2066-2069).
std::string comment_text(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t start = i;
    const std::optional<char32_t> c = next_code_point(text, i);
    if (c && *c >= 0x20 && *c < 0x7F && *c != '\\')
      out += static_cast<char>(*c);
    else if (c)
      out += fmt::format("<U+{:04X}>", static_cast<std::uint32_t>(*c));
    else
      out += fmt::format("<0x{:02X}>", static_cast<unsigned char>(text[start]));
  }
  return out;
}

/// The model file's name (without its folder) as the banners show it.
std::string source_name(const Model& model) {
  return comment_text(std::filesystem::path(model.source).filename().string());
}

std::string tex_escape(const std::string& text) {
  return std::regex_replace(text, std::regex("_"), "\\_");
}

/// LaTeX names of the inputs: q_{1}, \dot q_{1}, \ddot q_{1}, \mathrm{l1}.
NameMap tex_names(const Chain& chain) {
  NameMap names;
  const auto name_all = [&](const std::vector<GiNaC::symbol>& symbols, const std::string& tex) {
    for (std::size_t i = 0; i < symbols.size(); ++i)
      names[symbols[i]] = tex + "_{" + std::to_string(i + 1) + "}";
  };
  name_all(chain.in.q, "q");
  name_all(chain.in.qd, "\\dot q");
  name_all(chain.in.qdd, "\\ddot q");
  for (const auto& p : chain.in.params) names[p] = "\\mathrm{" + tex_escape(p.get_name()) + "}";
  return names;
}

/// The name of output i of `k` (column-major, 1-based): M_{2,1}, g_{2}, T.
std::string entry_name(const KernelProgram& k, std::size_t i) {
  if (k.rows * k.cols == 1) return k.tex;
  if (k.cols == 1) return k.tex + "_{" + std::to_string(i + 1) + "}";
  return k.tex + "_{" + std::to_string(i % k.rows + 1) + "," + std::to_string(i / k.rows + 1) + "}";
}

/// One kernel's equations: temporaries t_k (none for a closed form), then every output; an
/// output equal to an earlier one (M_{2,1} = M_{1,2}) is written as that one.
void latex_kernel(std::ostream& os, const KernelProgram& k, NameMap names) {
  os << "\\begin{align*}\n";
  std::vector<std::string> lines;
  for (std::size_t i = 0; i < k.program.temps.size(); ++i) {
    const Temp& t = k.program.temps[i];
    lines.push_back("t_{" + std::to_string(i) +
                    "} &= " + Printer(names, Syntax::latex).print(t.value));
    names[t.name] = "t_{" + std::to_string(i) + "}";
  }
  const auto& outputs = k.program.outputs;
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const bool number = GiNaC::is_a<GiNaC::numeric>(outputs[i]);
    const auto same = std::find_if(outputs.begin(), outputs.begin() + i,
                                   [&](const GiNaC::ex& o) { return o.is_equal(outputs[i]); });
    const std::string value = !number && same != outputs.begin() + i
                                  ? entry_name(k, same - outputs.begin())
                                  : Printer(names, Syntax::latex).print(outputs[i]);
    lines.push_back(entry_name(k, i) + " &= " + value);
  }
  for (std::size_t i = 0; i < lines.size(); ++i)
    os << lines[i] << (i + 1 < lines.size() ? " \\\\\n" : "\n");
  os << "\\end{align*}\n";
}

/// The kernels as LaTeX: per-entry closed forms in the joint variables where every value
/// stays within `closed_form_limit` nodes, otherwise (with a note saying so) the program of
/// intermediate quantities t_k of the generated code.
std::string latex(const Model& model, const Chain& chain, const std::vector<KernelProgram>& kernels,
                  std::size_t closed_form_limit, std::vector<std::string>& notes) {
  const ClosedForms closed = derive_closed_forms(chain, closed_form_limit);
  const NameMap names = tex_names(chain);
  std::ostringstream os;
  os << "% " << model.name << ": closed forms generated by dhgen " << generator_version()
     << " from " << source_name(model) << " (sha256 " << model.sha256 << "). Do not edit.\n"
     << "\\documentclass{article}\n\\usepackage{amsmath}\n\\usepackage[margin=2cm]{geometry}\n"
     << "\\allowdisplaybreaks\n\\begin{document}\n\\section*{" << tex_escape(model.name) << "}\n"
     << "$q_i$: joint variables, $\\dot q_i$ and $\\ddot q_i$ their rates (joints numbered from "
        "1); $t_k$: intermediate quantities. Matrix entries are indexed (row, column) from 1.\n";
  for (const KernelProgram& k : kernels) {
    os << "\\subsection*{" << tex_escape(k.name) << ": " << k.summary << "}\n";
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

/// The base parameters in the header: their count (and the rules'), the columns of the
/// regressor they lead, the map pi_b = K pi as its non-zero terms, and each one's grouping as
/// a comment.
void set_base_parameters(mu::data& data, const BaseGrouping& grouping, int dof) {
  const BaseParameters& base = grouping.base;
  data.set("standard_count", std::to_string(parameters_per_body * dof));
  data.set("base_count", std::to_string(base.count()));
  data.set("rules_count", std::to_string(grouping.rules_count));
  std::string columns, terms;
  mu::data groups{mu::data::type::list};
  for (int i = 0; i < base.count(); ++i) {
    columns += (i ? ", " : "") + std::to_string(base.columns[i]);
    groups.push_back(mu::data("pi_b[" + std::to_string(i) + "] = " + grouping.sums[i]));
    for (int j = 0; j < base.map.cols(); ++j)
      if (base.map(i, j) != 0)
        terms += fmt::format("{}{{{}, {}, {}}}", terms.empty() ? "" : ",\n    ", i, j,
                             double_literal(base.map(i, j)));
  }
  data.set("base_columns", columns);
  data.set("base_terms", terms);
  data.set("base_groups", groups);
}

std::atomic<long> calls_of_generate{0};

}  // namespace

long generate_calls() { return calls_of_generate; }

Generated generate(const Model& model, const GenerateOptions& options) {
  ++calls_of_generate;
  const auto start = std::chrono::steady_clock::now();
  const Chain chain = build_chain(model);
  const std::vector<KernelProgram> kernels = derive_kernels(chain);
  const NameMap inputs = input_names(chain);

  Generated g;
  g.robot = model.name;
  mu::data data;
  data.set("robot", model.name);
  data.set("version", generator_version());
  data.set("source", source_name(model));
  data.set("sha256", model.sha256);
  data.set("description", comment_text(model.description.empty() ? model.name : model.description));
  data.set("dof", std::to_string(model.dof()));
  data.set("task_rows", std::to_string(model.task.size()));
  data.set("frame_count", std::to_string(model.links.size()));
  data.set("param_count", std::to_string(model.parameters.size()));
  mu::data params{mu::data::type::list};
  for (std::size_t i = 0; i < model.parameters.size(); ++i) {
    mu::data p;
    p.set("name", model.parameters[i].name);
    p.set("value", double_literal(model.parameters[i].value));
    p.set("first", i == 0);
    params.push_back(p);
  }
  data.set("params", params);
  data.set("kernel_abi", embedded_template("kernel_abi.h"));
  data.set("kernel_sincos", embedded_template("kernel_sincos.h"));
  g.base = base_grouping(chain);
  set_base_parameters(data, g.base, model.dof());

  mu::data list{mu::data::type::list};
  for (std::size_t i = 0; i < kernels.size(); ++i) {
    const KernelProgram& k = kernels[i];
    PrintedKernel printed = print_kernel(k.program, inputs, chain.in.q, k.rows, k.symbol);
    g.kernels.push_back({k.name, printed.ops});
    const bool has_angles = !printed.angles.empty();
    const Signature s = signature(k, chain, has_angles);
    mu::data kd;
    kd.set("name", k.name);
    kd.set("summary", k.summary);
    kd.set("rows", std::to_string(k.rows));
    kd.set("cols", std::to_string(k.cols));
    kd.set("size", std::to_string(k.rows * k.cols));
    kd.set("mul", std::to_string(printed.ops.mul));
    kd.set("add", std::to_string(printed.ops.add));
    kd.set("calls", std::to_string(printed.ops.calls));
    kd.set("raw_signature", s.raw);
    kd.set("raw_definition", s.definition);
    kd.set("sincos_signature", s.sincos_raw);
    kd.set("sincos_definition", s.sincos_definition);
    kd.set("body_definition", s.body_definition);
    kd.set("body_call", s.body_call);
    kd.set("call", s.call);
    kd.set("eigen_signature", s.eigen);
    kd.set("eigen_call", s.eigen_call);
    kd.set("abi_definition", s.abi_definition);
    kd.set("abi_call", s.abi_call);
    kd.set("abi_sincos_definition", s.abi_sincos_definition);
    kd.set("abi_sincos_call", s.abi_sincos_call);
    kd.set("uses_params", s.uses_params);
    kd.set("has_angles", has_angles);
    kd.set("angle_count", std::to_string(printed.angles.size()));
    std::string angle_list;
    for (const std::string& a : printed.angles) angle_list += (angle_list.empty() ? "" : ", ") + a;
    kd.set("angles", angle_list);
    kd.set("one_function", !printed.only_function.empty());
    kd.set("only_function", printed.only_function);
    mu::data from_sincos{mu::data::type::list};
    for (const std::string& line : printed.from_sincos) from_sincos.push_back(mu::data(line));
    kd.set("from_sincos", from_sincos);
    kd.set("parts", parts(k, chain, s, printed));
    mu::data lines{mu::data::type::list};
    for (const std::string& line : printed.lines) lines.push_back(mu::data(line));
    kd.set("lines", lines);
    list.push_back(kd);
  }
  data.set("kernels", list);

  g.header = render("kernels.hpp.mustache", data);
  g.source = render("kernels.cpp.mustache", data);
  if (options.latex) g.latex = latex(model, chain, kernels, options.closed_form_limit, g.notes);
  g.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return g;
}

KernelSources kernel_sources(const Model& model) {
  Generated g = generate(model);
  return {std::move(g.header), std::move(g.source)};
}

void write_generated(const Generated& g, const std::string& dir, bool with_latex) {
  const std::filesystem::path folder = std::filesystem::path(dir) / g.robot;
  FileSet files = {{folder / (g.robot + ".hpp"), g.header},
                   {folder / (g.robot + ".cpp"), g.source}};
  if (with_latex) files.push_back({folder / (g.robot + ".tex"), g.latex});
  write_files(files);
}

}  // namespace dhgen
