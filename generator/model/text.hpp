// Numbers and lists as text in messages and reports: the one formatter and the one joiner that
// the model library, the generator, the runtime and the program share. (Files that must read
// back exactly use output/csv.hpp's format_number, the shortest round-trip form.)
#pragma once

#include <string>
#include <vector>

namespace dhgen {

/// `x` with `digits` significant digits as printf's %g writes it ("0.1", "1e-07", "-2.5",
/// "inf", "nan"); -0 prints as "0".
std::string significant(double x, int digits = 6);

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
