#include "chain.hpp"

#include <tuple>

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
  if (i < text.size()) exponent += std::stol(text.substr(i + 1));
  digits.erase(0, std::min(digits.find_first_not_of('0'), digits.size()));
  if (digits.empty()) return 0;
  GiNaC::numeric value(digits.c_str());
  const GiNaC::numeric scale = GiNaC::numeric(10).power(GiNaC::numeric(std::labs(exponent)));
  return exponent >= 0 ? value * scale : value / scale;
}

/// Expanded, exact: irrational constants such as sqrt(2) or cos(1/10) stay symbolic and
/// become numbers only when printed, so that results do not depend on summation order.
ex fold(const ex& e) { return e.expand(); }

Vec3 fold(const Vec3& v) { return {fold(v[0]), fold(v[1]), fold(v[2])}; }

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

Mat3 transpose(const Mat3& m) {
  Mat3 t;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) t[i][j] = m[j][i];
  return t;
}

Mat3 mul(const Mat3& a, const Mat3& b) {
  Mat3 out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out[i][j] = fold(a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j]);
  return out;
}

Vec3 mul(const Mat3& a, const Vec3& v) {
  return {fold(a[0][0] * v[0] + a[0][1] * v[1] + a[0][2] * v[2]),
          fold(a[1][0] * v[0] + a[1][1] * v[1] + a[1][2] * v[2]),
          fold(a[2][0] * v[0] + a[2][1] * v[1] + a[2][2] * v[2])};
}

/// The link of one DH row (given in its own frame) as seen from a frame `t` maps it into:
/// COM c' = R c + p, inertia about the new origin R I_c R^T + m (|c'|^2 1 - c' c'^T).
BodyInertia move_inertia(const ex& mass, const Vec3& com, const Mat3& inertia_com,
                         const Transform& t) {
  const Vec3 rc = mul(t.R, com);
  const Vec3 c = fold(Vec3{rc[0] + t.p[0], rc[1] + t.p[1], rc[2] + t.p[2]});
  const Mat3 rotated = mul(mul(t.R, inertia_com), transpose(t.R));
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

void accumulate(BodyInertia& into, const BodyInertia& b) {
  into.mass = fold(into.mass + b.mass);
  for (int i = 0; i < 3; ++i) {
    into.h[i] = fold(into.h[i] + b.h[i]);
    for (int j = 0; j < 3; ++j) into.I[i][j] = fold(into.I[i][j] + b.I[i][j]);
  }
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

Transform identity_transform() {
  return {{Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}}, Vec3{0, 0, 0}};
}

Transform compose(const Transform& a, const Transform& b) {
  const Vec3 rp = mul(a.R, b.p);
  return {mul(a.R, b.R), fold(Vec3{rp[0] + a.p[0], rp[1] + a.p[1], rp[2] + a.p[2]})};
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
    case Expr::Kind::pow: return GiNaC::pow(arg(0), arg(1));
    case Expr::Kind::sqrt: return GiNaC::sqrt(arg(0));
    case Expr::Kind::sin: return GiNaC::sin(arg(0));
    case Expr::Kind::cos: return GiNaC::cos(arg(0));
  }
  return 0;
}

Chain build_chain(const Model& model) {
  Chain chain;
  std::map<std::string, GiNaC::symbol> params;
  for (const Parameter& p : model.parameters) {
    chain.in.params.emplace_back(p.name);
    params.emplace(p.name, chain.in.params.back());
  }
  const auto value = [&](const Expr& e) { return fold(to_ginac(e, params)); };
  for (int k = 0; k < model.dof(); ++k) {
    const std::string i = std::to_string(k);
    chain.in.q.emplace_back("q" + i);
    chain.in.qd.emplace_back("qd" + i);
    chain.in.qdd.emplace_back("qdd" + i);
  }
  for (int i = 0; i < 3; ++i) chain.gravity[i] = value(model.gravity[i]);
  chain.task = model.task;

  // `acc` is the constant transform from the owner's joint frame (or the base) to the
  // frame reached so far.
  Transform acc = identity_transform();
  int owner = -1;
  for (const Link& link : model.links) {
    const ex a = value(link.a), alpha = value(link.alpha), d = value(link.d),
             theta = value(link.theta);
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
      chain.bodies.push_back(body);
      owner = k;
      acc = tail;
    }
    chain.frames.push_back({owner, acc});

    Mat3 inertia_com;
    const ex ixx = value(link.inertia[0]), iyy = value(link.inertia[1]), izz = value(link.inertia[2]);
    const ex ixy = value(link.inertia[3]), iyz = value(link.inertia[4]), ixz = value(link.inertia[5]);
    inertia_com = {Vec3{ixx, ixy, ixz}, Vec3{ixy, iyy, iyz}, Vec3{ixz, iyz, izz}};
    const BodyInertia moved = move_inertia(
        value(link.mass), Vec3{value(link.com[0]), value(link.com[1]), value(link.com[2])},
        inertia_com, acc);
    accumulate(owner < 0 ? chain.base_inertia : chain.bodies[owner].inertia, moved);
  }
  return chain;
}

}  // namespace dhgen
