// Numbers and lists as text in messages and reports: the one formatter and the one joiner that
// the model library, the generator, the runtime and the program share; and the shortest text
// that reads back exactly, for model files and generated code (CSV files use output/csv.hpp's
// format_number, fmt's shortest form, which is faster and may choose another exponent form).
#pragma once

#include <string>
#include <vector>

namespace dhgen {

/// `x` with `digits` significant digits as printf's %g writes it ("0.1", "1e-07", "-2.5",
/// "inf", "nan"); -0 prints as "0".
std::string significant(double x, int digits = 6);

/// The shortest %g text that strtod reads back as `x` exactly ("0.4318", "1e-05", "-0" for -0):
/// the form of numbers that must read back, in model files and generated code.
std::string round_trip(double x);

/// `items` with `separator` between them ("a, b, c").
std::string join(const std::vector<std::string>& items, const std::string& separator = ", ");

/// The entries of `v` (anything with size() and operator[]) through significant, joined.
template <class V>
std::string join_numbers(const V& v, const std::string& separator = ", ", int digits = 6) {
  std::string out;
  for (decltype(v.size()) i = 0; i < v.size(); ++i)
    out += (i ? separator : std::string()) + significant(v[i], digits);
  return out;
}

}  // namespace dhgen
