// The names a parameter or a model may take (expr.hpp: identifier_problem, is_identifier):
// one rule per refusal, so that a message says which rule a name breaks.
#include <algorithm>
#include <cctype>
#include <set>
#include <string>
#include <vector>

#include "expr.hpp"

namespace dhgen {

namespace {

// The names a parameter or model name cannot take, by why (identifier_problem says which).
// The expression language's own names:
const std::vector<std::string> expression_words = {"pi", "sqrt", "sin", "cos"};
// C++ keywords and alternative tokens:
const std::vector<std::string> cpp_keywords = {"alignas",
                                               "alignof",
                                               "and",
                                               "and_eq",
                                               "asm",
                                               "auto",
                                               "bitand",
                                               "bitor",
                                               "bool",
                                               "break",
                                               "case",
                                               "catch",
                                               "char",
                                               "char8_t",
                                               "char16_t",
                                               "char32_t",
                                               "class",
                                               "compl",
                                               "concept",
                                               "const",
                                               "consteval",
                                               "constexpr",
                                               "constinit",
                                               "const_cast",
                                               "continue",
                                               "co_await",
                                               "co_return",
                                               "co_yield",
                                               "decltype",
                                               "default",
                                               "delete",
                                               "do",
                                               "double",
                                               "dynamic_cast",
                                               "else",
                                               "enum",
                                               "explicit",
                                               "export",
                                               "extern",
                                               "false",
                                               "final",
                                               "float",
                                               "for",
                                               "friend",
                                               "goto",
                                               "if",
                                               "import",
                                               "inline",
                                               "int",
                                               "long",
                                               "module",
                                               "mutable",
                                               "namespace",
                                               "new",
                                               "noexcept",
                                               "not",
                                               "not_eq",
                                               "nullptr",
                                               "operator",
                                               "or",
                                               "or_eq",
                                               "override",
                                               "private",
                                               "protected",
                                               "public",
                                               "register",
                                               "reinterpret_cast",
                                               "requires",
                                               "return",
                                               "short",
                                               "signed",
                                               "sizeof",
                                               "static",
                                               "static_assert",
                                               "static_cast",
                                               "struct",
                                               "switch",
                                               "template",
                                               "this",
                                               "thread_local",
                                               "throw",
                                               "true",
                                               "try",
                                               "typedef",
                                               "typeid",
                                               "typename",
                                               "union",
                                               "unsigned",
                                               "using",
                                               "virtual",
                                               "void",
                                               "volatile",
                                               "wchar_t",
                                               "while",
                                               "xor",
                                               "xor_eq"};
// The namespaces, declarations and local names of the generated code (templates/, printer.cpp):
const std::vector<std::string> generated_names = {
    "std",         "Eigen",  "dhgen", "generated",   "Params",
    "to_array",    "params", "dof",   "task_rows",   "frame_count",
    "param_count", "k",      "table", "param_names", "param_defaults",
    "p",           "q",      "qd",    "qdd",         "out"};
// Macros that compilers predefine in GNU mode:
const std::vector<std::string> predefined_macros = {"linux", "unix", "i386"};

bool contains(const std::vector<std::string>& words, const std::string& name) {
  return std::find(words.begin(), words.end(), name) != words.end();
}

/// Names of the generated kernels' temporaries: t0, t1, ... and the sines and cosines
/// s1, c12, s1_2_10, sn0, cn3 (printer.cpp).
bool is_generated_local(const std::string& name) {
  const auto number_from = [&](std::size_t i, const char* allowed) {
    return i < name.size() && std::isdigit(static_cast<unsigned char>(name[i])) &&
           name.find_first_not_of(allowed, i) == std::string::npos;
  };
  if (name[0] == 't') return number_from(1, "0123456789");
  if (name[0] != 's' && name[0] != 'c') return false;
  return number_from(1, "0123456789_") ||
         (name.size() > 1 && name[1] == 'n' && number_from(2, "0123456789"));
}

}  // namespace

extern const char* const kernel_header_macros[];  // reserved_macros.cpp, made by the build

std::string identifier_problem(const std::string& name) {
  if (name.empty()) return "a name must not be empty";
  if (name.size() > 64) return "a name has at most 64 characters";
  if (!(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_'))
    return "a name starts with a letter or '_'";
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
      return std::string("a name holds letters, digits and '_' only, not '") +
             (std::isprint(static_cast<unsigned char>(c)) ? std::string(1, c)
                                                          : "a non-ASCII byte") +
             "'" + (c == '-' ? " (write '_' instead)" : "");
  static const std::set<std::string> macros = [] {
    std::set<std::string> out;
    for (const char* const* m = kernel_header_macros; *m; ++m) out.insert(*m);
    return out;
  }();
  if (contains(expression_words, name))
    return "pi, sqrt, sin and cos are the expressions' own names";
  if (contains(cpp_keywords, name))
    return "a C++ keyword cannot name anything generated code declares";
  if (contains(generated_names, name)) return "the generated code uses this name itself";
  if (is_generated_local(name))
    return "the generated code names its temporaries t0, t1, ... and its sines and cosines s1, "
           "c12, "
           "sn0, ...";
  if (contains(predefined_macros, name) || macros.count(name))
    return "a macro of the compiler or of the headers generated code includes (errno, M_PI, "
           "EIGEN_...)";
  return "";
}

bool is_identifier(const std::string& name) { return identifier_problem(name).empty(); }

}  // namespace dhgen
