#include "chain.hpp"

#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "printer.hpp"

namespace dhgen {

using GiNaC::ex;

namespace {

/// Exact rational from a decimal literal ("0.4318" -> 4318/10000, "1.8e-3" -> 18/10000).
GiNaC::numeric decimal(const std::string& text) {
  std::string digits;
  long exponent = 0;
  bool after_point = false;
  std::size_t i = 0;
  for (; i < text.size() && text[i] != 'e' && text[i] != 'E'; ++i) {
    if (text[i] == '.') {
      after_point = true;
      continue;
    }
    digits += text[i];
    if (after_point) --exponent;
  }
  if (i < text.size()) exponent += std::stol(text.substr(i + 1));  // bounded by parse_expr
  digits.erase(0, std::min(digits.find_first_not_of('0'), digits.size()));
  if (digits.empty()) return 0;
  GiNaC::numeric value(digits.c_str());
  const GiNaC::numeric scale = GiNaC::numeric(10).power(GiNaC::numeric(std::labs(exponent)));
  return exponent >= 0 ? value * scale : value / scale;
}

/// Expanded, exact: irrational constants such as sqrt(2) or cos(1/10) stay symbolic and
/// become numbers only when printed, so that results do not depend on summation order.
Algebra& exact() {
  thread_local Policy policy = Policy::identity();
  thread_local Algebra algebra(policy);
  return algebra;
}

ex fold(const ex& e) { return exact().reduce(e); }

/// A fresh Budget for the exact constants of one chain.
void restart_exact() { exact().policy() = Policy::identity(); }

Transform rot_x(const ex& angle) {
  const auto [c0, s0] = cos_sin(angle);
  const ex c = fold(c0), s = fold(s0);
  return {{Vec3{1, 0, 0}, Vec3{0, c, -s}, Vec3{0, s, c}}, Vec3{0, 0, 0}};
}

Transform rot_z(const ex& angle) {
  const auto [c0, s0] = cos_sin(angle);
  const ex c = fold(c0), s = fold(s0);
  return {{Vec3{c, -s, 0}, Vec3{s, c, 0}, Vec3{0, 0, 1}}, Vec3{0, 0, 0}};
}

Transform trans(const ex& x, const ex& y, const ex& z) {
  Transform t = identity_transform();
  t.p = {x, y, z};
  return t;
}

/// The link of one DH row (given in its own frame) as seen from a frame `t` maps it into:
/// COM c' = R c + p, inertia about the new origin R I_c R^T + m (|c'|^2 1 - c' c'^T).
BodyInertia move_inertia(const ex& mass, const Vec3& com, const Mat3& inertia_com,
                         const Transform& t) {
  const Vec3 c = exact().add(exact().mul(t.R, com), t.p);
  const Mat3 rotated = exact().mul(exact().mul(t.R, inertia_com), transpose(t.R));
  BodyInertia b;
  b.mass = mass;
  const ex cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
  for (int i = 0; i < 3; ++i) {
    b.h[i] = fold(mass * c[i]);
    for (int j = 0; j < 3; ++j)
      b.I[i][j] = fold(rotated[i][j] + mass * ((i == j ? cc : ex(0)) - c[i] * c[j]));
  }
  return b;
}

/// into += sign b
void accumulate(BodyInertia& into, const BodyInertia& b, int sign = 1) {
  into.mass = fold(into.mass + sign * b.mass);
  for (int i = 0; i < 3; ++i) {
    into.h[i] = fold(into.h[i] + sign * b.h[i]);
    for (int j = 0; j < 3; ++j) into.I[i][j] = fold(into.I[i][j] + sign * b.I[i][j]);
  }
}

/// Parameters (m, h, I about the origin) given in a frame as seen from a frame `t` maps it
/// into: h' = R h + m p and, with c = R h, I' = R I R^T + 2 (c.p) 1 - c p^T - p c^T
/// + m (|p|^2 1 - p p^T). Linear in the parameters, so valid for any values, physical or not.
BodyInertia transform_parameters(const BodyInertia& b, const Transform& t) {
  const Vec3 c = exact().mul(t.R, b.h);
  const Mat3 rotated = exact().mul(exact().mul(t.R, b.I), transpose(t.R));
  const ex cp = exact().dot(c, t.p), pp = exact().dot(t.p, t.p);
  BodyInertia out;
  out.mass = b.mass;
  for (int i = 0; i < 3; ++i) {
    out.h[i] = fold(c[i] + b.mass * t.p[i]);
    for (int j = 0; j < 3; ++j)
      out.I[i][j] = fold(rotated[i][j] + (i == j ? 2 * cp + b.mass * pp : ex(0)) - c[i] * t.p[j] -
                         t.p[i] * c[j] - b.mass * t.p[i] * t.p[j]);
  }
  return out;
}

// Constants the generator folds are at most this large (model.hpp).
constexpr double max_constant = kMaxConstant;
// Relative agreement required between a field's exact value and its double-precision value.
constexpr double agreement_rtol = 1e-9;

std::string shown(const ex& e) {
  std::ostringstream os;
  os << e;
  std::string text = os.str();
  return text.size() > 60 ? text.substr(0, 57) + "..." : text;
}

/// Checks every maximal constant sub-expression of `e` (the values the printer turns into
/// double literals): real and at most max_constant in magnitude.
void check_constants(const ex& e, const std::function<void(const std::string&)>& fail) {
  const ex v = e.evalf();
  if (!GiNaC::is_a<GiNaC::numeric>(v)) {
    for (std::size_t i = 0; i < e.nops(); ++i) check_constants(e.op(i), fail);
    return;
  }
  const GiNaC::numeric& n = GiNaC::ex_to<GiNaC::numeric>(v);
  if (!n.is_real()) fail("its constant " + shown(e) + " is not real in exact arithmetic");
  if (GiNaC::abs(n) > max_constant)
    fail("its constant " + (GiNaC::is_a<GiNaC::numeric>(e) ? "" : shown(e) + " = ") + shown(v) +
         " exceeds 1e15 in magnitude, the largest constant dhgen folds (products of a few of "
         "them must stay far from overflow)");
}

/// The exact value of the model field at `path` (docs/methods.md §1), checked so that the
/// generated code means what the numeric backends compute: GiNaC's errors (0^0, a division by
/// an exact zero) become model errors, constants are real and bounded, and the value at the
/// parameters' defaults agrees with the double-precision one.
ex field_value(const Model& model, const Expr& e, const std::string& path,
               const std::map<std::string, GiNaC::symbol>& params) {
  const auto fail = [&](const std::string& message) {
    const auto line = model.lines.find(path);
    throw ModelError(model.source, line == model.lines.end() ? 0 : line->second, path,
                     "'" + e.str() + "': " + message);
  };
  try {
    const ex value = fold(to_ginac(e, params));
    check_constants(value, fail);
    GiNaC::exmap at_defaults;
    std::map<std::string, double> defaults;
    for (const Parameter& p : model.parameters) {
      at_defaults[params.at(p.name)] = decimal(double_literal(p.value));
      defaults[p.name] = p.value;
    }
    const ex exact = value.subs(at_defaults).evalf();
    const double rounded = e.evaluate(defaults);
    if (!GiNaC::is_a<GiNaC::numeric>(exact) || !GiNaC::ex_to<GiNaC::numeric>(exact).is_real())
      fail("with the parameters' default values it is " + shown(exact) +
           " in exact arithmetic, not a real number");
    const double x = GiNaC::ex_to<GiNaC::numeric>(exact).to_double();
    if (!(std::abs(x - rounded) <=
          agreement_rtol * std::max({1.0, std::abs(x), std::abs(rounded)})))
      fail("it is " + double_literal(x) +
           " in exact arithmetic (as the generated code computes "
           "it) but " +
           double_literal(rounded) +
           " in double precision (as the numeric backends "
           "do), a cancellation that rounding decides; write the intended value directly");
    return value;
  } catch (const ModelError&) {
    throw;
  } catch (const ExpressionTooLarge& error) {
    fail(error.what());
  } catch (const std::exception& error) {
    fail(std::string("cannot be evaluated exactly: ") + error.what());
  }
  return 0;
}

}  // namespace

std::pair<ex, ex> cos_sin(const ex& angle) {
  const ex a = angle.expand();
  const ex k = a.coeff(GiNaC::Pi, 1);
  const ex x = (a - k * GiNaC::Pi).expand();
  if (!GiNaC::is_a<GiNaC::numeric>(k) || !GiNaC::ex_to<GiNaC::numeric>(2 * k).is_integer())
    return {GiNaC::cos(a), GiNaC::sin(a)};
  // angle = x + n pi/2: rotate (cos x, sin x) by quarter turns.
  const int n = static_cast<int>(GiNaC::mod(GiNaC::ex_to<GiNaC::numeric>(2 * k), 4).to_int());
  const ex c = GiNaC::cos(x), s = GiNaC::sin(x);
  switch (n) {
    case 1: return {-s, c};
    case 2: return {-c, -s};
    case 3: return {s, -c};
    default: return {c, s};
  }
}

Transform identity_transform() { return {identity3(), Vec3{0, 0, 0}}; }

Transform compose(const Transform& a, const Transform& b) {
  return {exact().mul(a.R, b.R), exact().add(exact().mul(a.R, b.p), a.p)};
}

ex to_ginac(const Expr& e, const std::map<std::string, GiNaC::symbol>& params) {
  const auto arg = [&](std::size_t i) { return to_ginac(e.args()[i], params); };
  switch (e.kind()) {
    case Expr::Kind::number: return decimal(e.text());
    case Expr::Kind::parameter: return params.at(e.text());
    case Expr::Kind::pi: return GiNaC::Pi;
    case Expr::Kind::neg: return -arg(0);
    case Expr::Kind::add: return arg(0) + arg(1);
    case Expr::Kind::sub: return arg(0) - arg(1);
    case Expr::Kind::mul: return arg(0) * arg(1);
    case Expr::Kind::div: return arg(0) / arg(1);
    case Expr::Kind::pow: {
      // GiNaC loses the power it allocates when evaluating it throws (0^0, 0^-1): refuse first.
      const ex base = arg(0), exponent = arg(1);
      if (base.is_zero() && GiNaC::is_a<GiNaC::numeric>(exponent) &&
          !GiNaC::ex_to<GiNaC::numeric>(exponent).is_positive())
        throw std::domain_error("0^" + shown(exponent) + " is undefined");
      return GiNaC::pow(base, exponent);
    }
    case Expr::Kind::sqrt: return GiNaC::sqrt(arg(0));
    case Expr::Kind::sin: return GiNaC::sin(arg(0));
    case Expr::Kind::cos: return GiNaC::cos(arg(0));
  }
  return 0;
}

ModelError budget_error(const Model& model, const std::string& what) {
  std::vector<std::pair<double, std::string>> sizes;
  for_each_value(model, [&](const std::string& path, const Expr& e) {
    if (e.expanded_terms() > 1) sizes.emplace_back(e.expanded_terms(), path);
  });
  std::stable_sort(sizes.begin(), sizes.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  if (sizes.empty())
    return ModelError(model.source, model.links.front().line, "links",
                      what + "; every value of the model is a single term");
  std::string largest;
  for (std::size_t i = 0; i < sizes.size() && i < 3; ++i)
    largest += (i ? ", " : "") + sizes[i].second + " (" +
               std::to_string(static_cast<long long>(sizes[i].first)) + " terms)";
  const auto line = model.lines.find(sizes.front().second);
  return ModelError(model.source, line == model.lines.end() ? 0 : line->second,
                    sizes.front().second,
                    what + "; the model's largest values once expanded: " + largest);
}

Chain grouped_chain(const Chain& chain) {
  restart_exact();
  Chain out = chain;
  for (int k = static_cast<int>(out.bodies.size()) - 1; k >= 0; --k) {
    Body& body = out.bodies[k];
    const BodyInertia& b = body.inertia;
    // The part of body k that moves as body k-1 does: for a revolute joint, the part
    // symmetric about the axis, unchanged by Rot_z (mass, first moment along z, Iyy about x
    // and y); for a prismatic one, the rotational inertia alone (no mass: the same about
    // every point), since the body does not turn relative to its parent.
    BodyInertia shared;
    if (body.joint == JointType::revolute) {
      shared.mass = b.mass;
      shared.h[2] = b.h[2];
      shared.I[0][0] = shared.I[1][1] = b.I[1][1];
    } else {
      shared.I = b.I;
    }
    accumulate(body.inertia, shared, -1);
    // Rigidly attached to the base, it causes no joint torque.
    if (k > 0) accumulate(out.bodies[k - 1].inertia, transform_parameters(shared, body.pre));
  }
  // The first revolute joint after prismatic ones only (or none) turns about its axis alone:
  // w = qd z, wd = qdd z, so Izz's torque is Izz qdd at that joint and nothing elsewhere,
  // as the rotor's is.
  for (Body& body : out.bodies) {
    if (body.joint != JointType::revolute) continue;
    body.inertia.I[2][2] = fold(body.inertia.I[2][2] + body.rotor);
    body.rotor = 0;
    break;
  }
  // A last body that is symmetric about its revolute axis (grouping leaves it no mass, and
  // here no first moment off the axis, no products of inertia and Ixx = Iyy) exerts the same
  // wrench on its parent at every angle: its angle can be taken 0 (its rate and acceleration
  // still enter), which spares turning its motion and its wrench through Rot_z(q).
  if (out.bodies.empty()) return out;
  Body& tip = out.bodies.back();
  const BodyInertia& t = tip.inertia;
  if (tip.joint == JointType::revolute && t.h[0].is_zero() && t.h[1].is_zero() &&
      t.I[0][1].is_zero() && t.I[0][2].is_zero() && t.I[1][2].is_zero() &&
      fold(t.I[0][0] - t.I[1][1]).is_zero()) {
    tip.angle = 0;
    tip.c = 1;
    tip.s = 0;
  }
  return out;
}

namespace {

/// A model value at a field path ("links[2].a") as an exact expression (field_value).
using FieldValue = std::function<ex(const Expr&, const std::string&)>;

/// The joint symbols q, q̇, q̈ (the parameters are declared before), gravity and the friction
/// law's constants.
void declare_inputs(const Model& model, const FieldValue& value, Chain& chain) {
  for (int k = 0; k < model.dof(); ++k) {
    const std::string i = std::to_string(k);
    chain.in.q.emplace_back("q" + i);
    chain.in.qd.emplace_back("qd" + i);
    chain.in.qdd.emplace_back("qdd" + i);
  }
  for (int i = 0; i < 3; ++i)
    chain.gravity[i] = value(model.gravity[i], "gravity[" + std::to_string(i + 1) + "]");
  chain.task = model.task;
  chain.coulomb = model.coulomb;
  chain.coulomb_velocity = decimal(double_literal(model.coulomb_velocity));
}

/// Row `link`'s frame: a fixed row folds into `acc` (the constant transform from the owner's
/// joint frame, or the base, to the frame reached so far); a joint row becomes a body, which
/// then owns what follows.
void add_frame(const Model& model, const Link& link, const FieldValue& field, Chain& chain,
               Transform& acc, int& owner) {
  const auto item = [&](const Expr& e, const std::string& name, int i) {
    return field(e, name + "[" + std::to_string(i + 1) + "]");
  };
  const ex a = field(link.a, "a"), alpha = field(link.alpha, "alpha"), d = field(link.d, "d"),
           theta = field(link.theta, "theta");
  const bool standard = model.convention == Convention::standard;
  const Transform head = standard ? identity_transform() : compose(rot_x(alpha), trans(a, 0, 0));
  const Transform tail = standard ? compose(trans(a, 0, 0), rot_x(alpha)) : identity_transform();
  if (link.joint == JointType::fixed) {
    acc = compose(compose(compose(acc, head), compose(rot_z(theta), trans(0, 0, d))), tail);
  } else {
    Body body;
    body.joint = link.joint;
    const int k = static_cast<int>(chain.bodies.size());
    if (link.joint == JointType::revolute) {
      body.pre = compose(compose(acc, head), trans(0, 0, d));
      body.angle = chain.in.q[k] + theta;
      std::tie(body.c, body.s) = cos_sin(body.angle);
    } else {
      body.pre = compose(compose(acc, head), compose(rot_z(theta), trans(0, 0, d)));
      body.angle = 0;
      body.c = 1;
      body.s = 0;
    }
    const ex G = field(link.G, "G");
    body.rotor = fold(G * G * field(link.Jm, "Jm"));
    body.viscous = fold(G * G * field(link.B, "B"));
    for (int i = 0; i < 2; ++i) body.coulomb[i] = fold(GiNaC::abs(G) * item(link.Tc[i], "Tc", i));
    chain.bodies.push_back(body);
    owner = k;
    acc = tail;
  }
  chain.frames.push_back({owner, acc});
}

/// Row `link`'s mass, first moment and inertia, moved by `acc` into its owner's frame and
/// added to the owner (or to the base's, which nothing moves).
void add_inertia(const Link& link, const FieldValue& field, const Transform& acc, int owner,
                 Chain& chain) {
  const auto item = [&](const Expr& e, const std::string& name, int i) {
    return field(e, name + "[" + std::to_string(i + 1) + "]");
  };
  std::array<ex, 6> in;
  for (int i = 0; i < 6; ++i) in[i] = item(link.inertia[i], "inertia", i);
  const Mat3 inertia_com = {Vec3{in[0], in[3], in[5]}, Vec3{in[3], in[1], in[4]},
                            Vec3{in[5], in[4], in[2]}};
  const BodyInertia moved = move_inertia(
      field(link.mass, "mass"),
      Vec3{item(link.com[0], "com", 0), item(link.com[1], "com", 1), item(link.com[2], "com", 2)},
      inertia_com, acc);
  accumulate(owner < 0 ? chain.base_inertia : chain.bodies[owner].inertia, moved);
}

}  // namespace

Chain build_chain(const Model& model) {
  restart_exact();
  Chain chain;
  std::map<std::string, GiNaC::symbol> params;
  for (const Parameter& p : model.parameters) {
    chain.in.params.emplace_back(p.name);
    chain.in.param_values.push_back(p.value);
    params.emplace(p.name, chain.in.params.back());
  }
  const FieldValue value = [&](const Expr& e, const std::string& path) {
    return field_value(model, e, path, params);
  };
  declare_inputs(model, value, chain);
  Transform acc = identity_transform();
  int owner = -1;
  // A row whose constants (its frame, its inertia moved into a joint frame) outgrow the
  // budget of exact arithmetic is named with the model's largest values.
  std::size_t row = 0;
  try {
    for (; row < model.links.size(); ++row) {
      const std::string at = "links[" + std::to_string(row + 1) + "].";
      const FieldValue field = [&](const Expr& e, const std::string& name) {
        return value(e, at + name);
      };
      add_frame(model, model.links[row], field, chain, acc, owner);
      add_inertia(model.links[row], field, acc, owner, chain);
    }
  } catch (const ExpressionTooLarge& e) {
    throw budget_error(model, "the exact constants of links[" + std::to_string(row + 1) + "]" +
                                  line_note(model.links[row].line) + ": " + e.what());
  }
  return chain;
}

}  // namespace dhgen
