// A kernel's program as statements (printer.hpp, print_kernel): its angles' sines and cosines,
// the temporaries, the outputs, and the parts of a long program.
#include <algorithm>
#include <functional>
#include <map>
#include <set>

#include "printer.hpp"
#include "printer_detail.hpp"

namespace dhgen {

using GiNaC::ex;
using printing::is_constant;
using printing::is_trig;

namespace {

/// An angle as a sum of joint angles, each with sign +1 or -1, plus a rest free of them.
struct AngleTerms {
  std::vector<std::pair<int, int>> joints;  // (joint index, sign)
  ex rest = 0;
  bool linear = true;  // false: some joint angle with another coefficient (or not linearly)
};
AngleTerms angle_terms(const ex& angle, const std::vector<GiNaC::symbol>& joint_angles) {
  AngleTerms out;
  const ex expanded = angle.expand();
  ex rest = expanded, sum = 0;
  for (std::size_t k = 0; k < joint_angles.size(); ++k) {
    const ex c = rest.coeff(joint_angles[k], 1);
    if (c.is_equal(1) || c.is_equal(-1)) {
      out.joints.emplace_back(static_cast<int>(k), c.is_equal(1) ? 1 : -1);
    } else if (!c.is_zero()) {
      out.linear = false;
    }
    sum += c * joint_angles[k];
    rest = rest.coeff(joint_angles[k], 0);
  }
  for (const GiNaC::symbol& q : joint_angles) out.linear = out.linear && !rest.has(q);
  out.linear = out.linear && (expanded - sum - rest).expand().is_zero();
  out.rest = rest;
  return out;
}

/// s23/c23 name sin/cos(q[1] + q[2]) (1-based joints); other angles are numbered n0, n1, ...
std::string angle_suffix(const AngleTerms& terms, std::size_t joint_count, int& generic) {
  std::string suffix;
  bool plain_sum = terms.linear && terms.rest.is_zero();
  for (const auto& [k, sign] : terms.joints) {
    if (joint_count > 9 && !suffix.empty()) suffix += "_";
    suffix += std::to_string(k + 1);
    plain_sum = plain_sum && sign == 1;
  }
  if (!plain_sum || suffix.empty()) suffix = "n" + std::to_string(generic++);
  return suffix;
}

/// Statements setting sin_a[i] and cos_a[i] to the sine and cosine of `angle` from those of the
/// joint angles (sin_q, cos_q) by the angle-sum identities; an angle that is not a signed
/// sum of joint angles (plus a rest) from q itself. Adds the inputs the statements read to
/// `reads`, and sets `reads_sincos` if they read sin_q and cos_q.
std::vector<std::string> angle_from_sincos(std::size_t i, const ex& angle, const AngleTerms& terms,
                                           const NameMap& names, Printer::ExSet& reads,
                                           bool& reads_sincos) {
  const std::string at = "[" + std::to_string(i) + "]";
  const std::string sn = "sin_a" + at, cs = "cos_a" + at;
  if (!terms.linear || terms.joints.empty()) {
    Printer p(names);
    const std::string arg = p.print(angle);
    reads.insert(p.reads().begin(), p.reads().end());
    return {sn + " = std::sin(" + arg + ");", cs + " = std::cos(" + arg + ");"};
  }
  const auto joint = [](const std::pair<int, int>& j) {
    const std::string k = "[" + std::to_string(j.first) + "]";
    return std::pair{(j.second < 0 ? "-sin_q" : "sin_q") + k, "cos_q" + k};
  };
  reads_sincos = true;
  const auto [s0, c0] = joint(terms.joints[0]);
  std::vector<std::string> lines = {sn + " = " + s0 + ";", cs + " = " + c0 + ";"};
  const auto add = [&](const std::string& s, const std::string& c) {
    lines.push_back("dhgen::trig::add_angle(" + sn + ", " + cs + ", " + s + ", " + c + ");");
  };
  for (std::size_t j = 1; j < terms.joints.size(); ++j) {
    const auto [s, c] = joint(terms.joints[j]);
    add(s, c);
  }
  if (!terms.rest.is_zero()) {  // an offset: a number, or of named parameters
    Printer p(names);
    const bool number = is_constant(terms.rest);
    const auto call = [&](const ex& fn, const char* name) {
      return number ? p.print(fn) : std::string("std::") + name + "(" + p.print(terms.rest) + ")";
    };
    add(call(GiNaC::sin(terms.rest), "sin"), call(GiNaC::cos(terms.rest), "cos"));
    reads.insert(p.reads().begin(), p.reads().end());
  }
  return lines;
}

/// The temporaries of parts of `size` and the outputs (in the last part), as statements of
/// the parts; `names` maps the sines and cosines to their slots of v.
void print_parts(const Program& program, const NameMap& inputs, NameMap& names, std::size_t size,
                 int rows, const std::string& matrix_name, PrintedKernel& out);

/// The entries of `reads` that are inputs (named in `inputs`).
Printer::ExSet inputs_read(const Printer::ExSet& reads, const NameMap& inputs) {
  Printer::ExSet out;
  for (const ex& e : reads)
    if (inputs.count(e)) out.insert(e);
  return out;
}

/// "out[i] = ...;", commented with the matrix entry it is.
std::string output_line(Printer& printer, const Program& program, std::size_t i, int rows,
                        const std::string& matrix_name) {
  const std::size_t size = program.outputs.size();
  const bool matrix = rows > 1 && size > static_cast<std::size_t>(rows);
  const std::string entry = matrix ? "  // " + matrix_name + "(" + std::to_string(i % rows) + ", " +
                                         std::to_string(i / rows) + ")"
                                   : "";
  return "out[" + std::to_string(i) + "] = " + printer.print(program.outputs[i]) + ";" + entry;
}

}  // namespace

PrintedKernel print_kernel(const Program& program, const NameMap& inputs,
                           const std::vector<GiNaC::symbol>& joint_angles, int rows,
                           const std::string& matrix_name, PartSizes sizes) {
  NameMap names = inputs;
  PrintedKernel out;
  const bool split = program.temps.size() > sizes.max_part_temps;

  // sin/cos of each distinct angle, computed once, in order of first use; each function
  // is named only where the kernel uses it.
  std::vector<ex> angles;
  std::set<ex, GiNaC::ex_is_less> seen, used;
  const auto find_trig = [&](const ex& e) {
    for (GiNaC::const_preorder_iterator it = e.preorder_begin(); it != e.preorder_end(); ++it)
      if (is_trig(*it)) {
        if (is_constant(it->op(0))) continue;
        used.insert(*it);
        if (seen.insert(it->op(0)).second) angles.push_back(it->op(0));
      }
  };
  for (const Temp& t : program.temps) find_trig(t.value);
  for (const ex& o : program.outputs) find_trig(o);
  // GiNaC orders terms by hash values that change from build to build: sort by text. The
  // angles are computed from the inputs before any sine is named (a parameter's sine inside
  // an angle, `theta: sin(l1)`, is a call there).
  Printer angle_printer(inputs);
  std::vector<std::pair<std::string, ex>> by_text;
  for (const ex& angle : angles) by_text.emplace_back(Printer(names).print(angle), angle);
  std::sort(by_text.begin(), by_text.end(), [](const auto& a, const auto& b) {
    return a.first.size() != b.first.size() ? a.first.size() < b.first.size() : a.first < b.first;
  });
  if (split) out.lines.push_back("");  // the declaration of v, once its size is known
  int generic = 0;
  for (std::size_t i = 0; i < by_text.size(); ++i) {
    const ex& angle = by_text[i].second;
    const AngleTerms terms = angle_terms(angle, joint_angles);
    const std::string suffix = angle_suffix(terms, joint_angles.size(), generic);
    out.angles.push_back(angle_printer.print(angle));
    const std::vector<std::string> lines =
        angle_from_sincos(i, angle, terms, inputs, out.angle_reads, out.reads_sin_q);
    out.from_sincos.insert(out.from_sincos.end(), lines.begin(), lines.end());
    const std::pair<ex, std::string> functions[] = {{GiNaC::sin(angle), "sin_a"},
                                                    {GiNaC::cos(angle), "cos_a"}};
    if (by_text.size() == 1 && used.size() == 1)
      out.only_function = used.count(GiNaC::sin(angle)) ? "sin" : "cos";
    for (const auto& [fn, array] : functions) {
      if (used.count(fn) == 0) continue;
      const std::string name =
          split ? "v[" + std::to_string(out.shared++) + "]" : array.substr(0, 1) + suffix;
      names[fn] = name;
      out.lines.push_back((split ? "" : "const auto ") + name + " = " + array + "[" +
                          std::to_string(i) + "];");
      out.ops.calls += 1;
      out.angle_calls += 1;
      (array == "sin_a" ? out.reads_sin_a : out.reads_cos_a) = true;
    }
  }
  out.ops += angle_printer.ops();
  out.angle_reads.insert(angle_printer.reads().begin(), angle_printer.reads().end());

  if (split) {
    print_parts(program, inputs, names, sizes.part_temps, rows, matrix_name, out);
    out.lines[0] = "V v[" + std::to_string(out.shared) +
                   "];  // sines, cosines and temporaries that the parts share";
    return out;
  }
  Printer printer(names);
  for (std::size_t i = 0; i < program.temps.size(); ++i) {
    const std::string name = "t" + std::to_string(i);
    out.lines.push_back("const auto " + name + " = " + printer.print(program.temps[i].value) + ";");
    names[program.temps[i].name] = name;
  }
  for (std::size_t i = 0; i < program.outputs.size(); ++i)
    out.lines.push_back(output_line(printer, program, i, rows, matrix_name));
  out.ops += printer.ops();
  out.reads = inputs_read(printer.reads(), inputs);
  return out;
}

OpCount operation_count(const Program& program, const std::vector<GiNaC::symbol>& joint_angles) {
  NameMap inputs;
  const auto name_inputs = [&](const ex& e) {
    for (const ex& s : symbols_of(e)) inputs.emplace(s, "x");
  };
  for (const Temp& t : program.temps) name_inputs(t.value);
  for (const ex& o : program.outputs) name_inputs(o);
  for (const Temp& t : program.temps) inputs.erase(t.name);
  for (const GiNaC::symbol& q : joint_angles) inputs.emplace(q, "x");
  return print_kernel(program, inputs, joint_angles).ops;
}

namespace {

void print_parts(const Program& program, const NameMap& inputs, NameMap& names, std::size_t size,
                 int rows, const std::string& matrix_name, PrintedKernel& out) {
  const std::size_t n = program.temps.size(), count = (n + size - 1) / size;
  std::map<ex, std::size_t, GiNaC::ex_is_less> index;
  for (std::size_t i = 0; i < n; ++i) index.emplace(program.temps[i].name, i);
  // The last part that reads each temporary (the outputs are in the last part).
  std::vector<std::size_t> last(n, 0);
  // Temporaries outside sin/cos calls (those come from v).
  const std::function<void(const ex&, std::size_t)> note_reads = [&](const ex& e,
                                                                     std::size_t part) {
    if (is_trig(e)) return;
    if (GiNaC::is_a<GiNaC::symbol>(e)) {
      if (const auto it = index.find(e); it != index.end())
        last[it->second] = std::max(last[it->second], part);
      return;
    }
    for (std::size_t k = 0; k < e.nops(); ++k) note_reads(e.op(k), part);
  };
  out.parts.resize(count);
  for (std::size_t i = 0; i < n; ++i) note_reads(program.temps[i].value, i / size);
  for (const ex& o : program.outputs) note_reads(o, count - 1);

  std::vector<std::vector<std::size_t>> released(count + 1);  // slots part k - 1 reads last
  std::vector<std::size_t> free_slots;
  Printer printer(names);
  for (std::size_t part = 0; part < count; ++part) {
    std::vector<std::string>& lines = out.parts[part].lines;
    const std::size_t end = std::min(n, (part + 1) * size);
    for (std::size_t i = part * size; i < end; ++i) {
      const std::string name = "t" + std::to_string(i);
      lines.push_back("const auto " + name + " = " + printer.print(program.temps[i].value) + ";");
      names[program.temps[i].name] = name;
    }
    // Temporaries that later parts read move to v once this part has formed them, into the
    // slots of values that no later part reads.
    free_slots.insert(free_slots.end(), released[part + 1].begin(), released[part + 1].end());
    for (std::size_t i = part * size; i < end; ++i) {
      if (last[i] == part) continue;
      std::size_t slot = out.shared;
      if (free_slots.empty()) {
        ++out.shared;
      } else {
        slot = free_slots.back();
        free_slots.pop_back();
      }
      const std::string name = "v[" + std::to_string(slot) + "]";
      lines.push_back(name + " = dhgen::lanes::as<V>(t" + std::to_string(i) + ");");
      names[program.temps[i].name] = name;
      released[last[i] + 1].push_back(slot);
    }
    if (part + 1 < count) out.parts[part].symbols = inputs_read(printer.take_reads(), inputs);
  }
  for (std::size_t i = 0; i < program.outputs.size(); ++i)
    out.parts.back().lines.push_back(output_line(printer, program, i, rows, matrix_name));
  out.parts.back().symbols = inputs_read(printer.take_reads(), inputs);
  for (const PrintedPart& part : out.parts)
    out.reads.insert(part.symbols.begin(), part.symbols.end());
  out.ops += printer.ops();
}

}  // namespace

}  // namespace dhgen
