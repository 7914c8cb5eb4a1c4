#include "printer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

namespace dhgen {

using GiNaC::ex;

OpCount& OpCount::operator+=(const OpCount& o) {
  mul += o.mul;
  add += o.add;
  calls += o.calls;
  return *this;
}

std::string double_literal(double value) {
  // Never an inf or nan token in C++: build_chain bounds the model's constants, so this is
  // an internal error.
  if (!std::isfinite(value)) throw std::domain_error("a constant of the generated code is not finite");
  char buffer[40];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof buffer, "%.*g", precision, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  std::string text(buffer);
  if (text.find_first_of(".en") == std::string::npos) text += ".0";
  return text;
}

namespace {

double to_double(const ex& e) {
  const GiNaC::numeric value = GiNaC::ex_to<GiNaC::numeric>(e.evalf());
  if (!value.is_real()) throw std::domain_error("a constant of the generated code is not real");
  return value.to_double();
}

/// Constants stay exact through derivation (sqrt(2), cos(1/10)) and become numbers here.
bool is_constant(const ex& e) {
  for (GiNaC::const_preorder_iterator it = e.preorder_begin(); it != e.preorder_end(); ++it)
    if (GiNaC::is_a<GiNaC::symbol>(*it)) return false;
  return true;
}

bool is_negative_number(const ex& e) {
  return GiNaC::is_a<GiNaC::numeric>(e) && to_double(e) < 0;
}

/// A product's numeric coefficient and its other factors.
std::pair<double, std::vector<ex>> split_product(const ex& e) {
  double coeff = 1.0;
  std::vector<ex> factors;
  if (!GiNaC::is_a<GiNaC::mul>(e)) return {coeff, {e}};
  for (std::size_t i = 0; i < e.nops(); ++i) {
    if (is_constant(e.op(i))) coeff *= to_double(e.op(i));
    else factors.push_back(e.op(i));
  }
  return {coeff, factors};
}

/// s23/c23 name sin/cos(q[1] + q[2]) (1-based joints); other angles are numbered n0, n1, ...
std::string angle_suffix(const ex& angle, const std::vector<GiNaC::symbol>& joint_angles, int& generic) {
  std::string suffix;
  bool plain_sum = true;
  ex rest = angle.expand();
  for (std::size_t k = 0; k < joint_angles.size(); ++k) {
    const ex c = rest.coeff(joint_angles[k], 1);
    if (c.is_equal(1)) {
      if (joint_angles.size() > 9 && !suffix.empty()) suffix += "_";
      suffix += std::to_string(k + 1);
    } else if (!c.is_zero()) {
      plain_sum = false;
    }
    rest = rest.coeff(joint_angles[k], 0);
  }
  if (!plain_sum || suffix.empty() || !rest.is_zero()) suffix = "n" + std::to_string(generic++);
  return suffix;
}

}  // namespace

std::string Printer::print(const ex& e) {
  if (is_constant(e)) return double_literal(to_double(e));
  if (auto it = names_.find(e); it != names_.end()) return it->second;
  if (GiNaC::is_a<GiNaC::add>(e)) return print_add(e);
  if (GiNaC::is_a<GiNaC::mul>(e)) return print_mul(e);
  if (GiNaC::is_a<GiNaC::power>(e)) return print_power(e);
  throw std::logic_error(std::string("cannot print ") + GiNaC::ex_to<GiNaC::basic>(e).class_name() +
                         " in generated code");
}

std::string Printer::print_add(const ex& e) {
  // Each term as (negative?, text of its magnitude), sorted by text for a stable order.
  std::vector<std::pair<std::string, bool>> terms;
  for (std::size_t i = 0; i < e.nops(); ++i) {
    const ex& t = e.op(i);
    const auto [coeff, factors] = split_product(t);
    const bool negative = coeff < 0;
    terms.emplace_back(print(negative ? ex(-t) : t), negative);
  }
  std::sort(terms.begin(), terms.end(), [](const auto& a, const auto& b) {
    if (a.second != b.second) return !a.second;  // positive terms first
    return a.first < b.first;
  });
  ops_.add += static_cast<int>(terms.size()) - 1;
  std::string out = terms[0].second ? "-" + terms[0].first : terms[0].first;
  for (std::size_t i = 1; i < terms.size(); ++i)
    out += (terms[i].second ? " - " : " + ") + terms[i].first;
  return "(" + out + ")";
}

std::string Printer::print_mul(const ex& e) {
  const auto [coeff, factors] = split_product(e);
  std::vector<std::string> numerators, denominators;
  for (const ex& f : factors) {
    if (GiNaC::is_a<GiNaC::power>(f) && is_negative_number(f.op(1))) {
      denominators.push_back(factor(GiNaC::pow(f.op(0), -f.op(1))));
    } else {
      numerators.push_back(factor(f));
    }
  }
  std::sort(numerators.begin(), numerators.end());
  std::sort(denominators.begin(), denominators.end());
  const double magnitude = std::abs(coeff);
  if (magnitude != 1.0 || numerators.empty()) numerators.insert(numerators.begin(), double_literal(magnitude));
  std::string out;
  for (std::size_t i = 0; i < numerators.size(); ++i) out += (i ? "*" : "") + numerators[i];
  for (const std::string& d : denominators) out += "/" + d;
  ops_.mul += static_cast<int>(numerators.size() + denominators.size()) - 1;
  return coeff < 0 ? "(-" + out + ")" : out;
}

std::string Printer::print_power(const ex& e) {
  const ex& base = e.op(0);
  const ex& exponent = e.op(1);
  if (exponent.is_equal(GiNaC::numeric(1, 2))) {
    ops_.calls += 1;
    return "std::sqrt(" + print(base) + ")";
  }
  if (GiNaC::is_a<GiNaC::numeric>(exponent) && GiNaC::ex_to<GiNaC::numeric>(exponent).is_integer()) {
    const int n = GiNaC::ex_to<GiNaC::numeric>(exponent).to_int();
    if (n > 0) {
      const std::string b = factor(base);
      std::string out = b;
      for (int i = 1; i < n; ++i) out += "*" + b;
      ops_.mul += n - 1;
      return "(" + out + ")";
    }
    const std::string inverse = factor(GiNaC::pow(base, -n));
    ops_.mul += 1;
    return "(1.0/" + inverse + ")";
  }
  ops_.calls += 1;
  return "std::pow(" + print(base) + ", " + print(exponent) + ")";
}

std::string Printer::factor(const ex& e) {
  const std::string text = print(e);
  const bool product = GiNaC::is_a<GiNaC::mul>(e) && names_.count(e) == 0;
  return product && text[0] != '(' ? "(" + text + ")" : text;
}

std::string Printer::statement(const ex& e) {
  const std::string text = print(e);
  if (text.front() != '(') return text;
  // Drop the outer parentheses only if they enclose the whole text.
  int depth = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    depth += text[i] == '(' ? 1 : text[i] == ')' ? -1 : 0;
    if (depth == 0 && i + 1 < text.size()) return text;
  }
  return text.substr(1, text.size() - 2);
}

PrintedKernel print_kernel(const Program& program, const NameMap& inputs,
                           const std::vector<GiNaC::symbol>& joint_angles) {
  NameMap names = inputs;
  PrintedKernel out;

  // sin/cos of each distinct angle, computed once, in order of first use; each function
  // is emitted only where the kernel uses it.
  std::vector<ex> angles;
  std::set<ex, GiNaC::ex_is_less> seen, used;
  const auto find_trig = [&](const ex& e) {
    for (GiNaC::const_preorder_iterator it = e.preorder_begin(); it != e.preorder_end(); ++it)
      if (GiNaC::is_the_function<GiNaC::sin_SERIAL>(*it) || GiNaC::is_the_function<GiNaC::cos_SERIAL>(*it)) {
        if (is_constant(it->op(0))) continue;
        used.insert(*it);
        if (seen.insert(it->op(0)).second) angles.push_back(it->op(0));
      }
  };
  for (const Temp& t : program.temps) find_trig(t.value);
  for (const ex& o : program.outputs) find_trig(o);
  // GiNaC orders terms by hash values that change from build to build: sort by text.
  Printer angle_printer(names);
  std::vector<std::pair<std::string, ex>> by_text;
  for (const ex& angle : angles) by_text.emplace_back(Printer(names).statement(angle), angle);
  std::sort(by_text.begin(), by_text.end(), [](const auto& a, const auto& b) {
    return a.first.size() != b.first.size() ? a.first.size() < b.first.size() : a.first < b.first;
  });
  angles.clear();
  for (const auto& [text, angle] : by_text) angles.push_back(angle);
  int generic = 0;
  for (const ex& angle : angles) {
    const std::string suffix = angle_suffix(angle, joint_angles, generic);
    const std::string arg = angle_printer.statement(angle);
    const std::pair<ex, std::string> functions[] = {{GiNaC::sin(angle), "sin"}, {GiNaC::cos(angle), "cos"}};
    for (const auto& [fn, call] : functions) {
      if (used.count(fn) == 0) continue;
      const std::string name = call.substr(0, 1) + suffix;
      names[fn] = name;
      out.lines.push_back("const double " + name + " = std::" + call + "(" + arg + ");");
      out.ops.calls += 1;
    }
  }
  out.ops += angle_printer.ops();

  Printer printer(names);
  for (std::size_t i = 0; i < program.temps.size(); ++i) {
    const std::string name = "t" + std::to_string(i);
    out.lines.push_back("const double " + name + " = " + printer.statement(program.temps[i].value) + ";");
    names[program.temps[i].name] = name;
  }
  for (std::size_t i = 0; i < program.outputs.size(); ++i)
    out.lines.push_back("out[" + std::to_string(i) + "] = " + printer.print(program.outputs[i]) + ";");
  out.ops += printer.ops();
  return out;
}

}  // namespace dhgen
