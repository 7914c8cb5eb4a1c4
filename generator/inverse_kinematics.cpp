// ik_structure: the arm's joint axes at q = 0 (product-of-exponentials form) and the test of
// the structures the subproblem solver of templates/abi/kernel_ik.h covers (docs/methods.md §3).
#include "inverse_kinematics.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "algorithms.hpp"
#include "printer.hpp"

namespace dhgen {

using GiNaC::ex;

namespace {

using V3 = Eigen::Vector3d;

/// The chain at q = 0 as numbers: joint axes and points, the end frame; false when a value
/// depends on a named parameter.
struct Home {
  std::vector<V3> w, p;
  Eigen::Matrix3d MR;
  V3 Mp;
};

bool number(const ex& e, const GiNaC::exmap& at_zero, double& out) {
  const ex v = e.subs(at_zero).evalf();
  if (!GiNaC::is_a<GiNaC::numeric>(v)) return false;
  out = GiNaC::ex_to<GiNaC::numeric>(v).to_double();
  return true;
}

bool home_geometry(const Chain& chain, Home& home) {
  Policy policy = Policy::identity();
  Derivation d(chain, policy);
  const Poses poses = joint_poses(d);
  GiNaC::exmap at_zero;
  for (const GiNaC::symbol& q : chain.in.q) at_zero[q] = 0;
  bool ok = true;
  const auto vec = [&](const Vec3& v) {
    V3 out;
    for (int i = 0; i < 3; ++i) ok = number(v[i], at_zero, out[i]) && ok;
    return out;
  };
  for (int k = 0; k < d.n(); ++k) {
    home.w.push_back(vec(poses.axis[k]).normalized());
    home.p.push_back(vec(poses.origin[k]));
  }
  const auto [p, R] = frame_pose(d, poses, static_cast<int>(chain.frames.size()) - 1);
  home.Mp = vec(p);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) ok = number(R[i][j], at_zero, home.MR(i, j)) && ok;
  return ok;
}

/// The point nearest the lines (p[i], w[i]) in the least-squares sense, and the largest of its
/// distances from them.
V3 nearest_point(const std::vector<V3>& p, const std::vector<V3>& w, double& worst) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  V3 b = V3::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - w[i] * w[i].transpose();
    A += P;
    b += P * p[i];
  }
  const V3 x = A.colPivHouseholderQr().solve(b);
  worst = 0;
  for (std::size_t i = 0; i < p.size(); ++i) worst = std::max(worst, (x - p[i]).cross(w[i]).norm());
  return x;
}

bool parallel(const V3& a, const V3& b) { return a.cross(b).norm() < 1e-9; }
/// Distance from point x to the line (p, w).
double off_line(const V3& x, const V3& p, const V3& w) { return (x - p).cross(w).norm(); }

/// Which structure the first three joints have, or why none: fills ik.structure and ik.o.
std::string first_three(const Home& h, const V3& c, double tol, IkStructure& ik) {
  const bool revolute3 = ik.revolute[2];
  if (!ik.revolute[0] || !ik.revolute[1]) return "joints 1 and 2 are not both revolute";
  if (parallel(h.w[0], h.w[1])) return "axes 1 and 2 are parallel";
  if (revolute3 && parallel(h.w[1], h.w[2])) {
    if (off_line(h.p[2], h.p[1], h.w[1]) < tol) return "axes 2 and 3 coincide";
    if (off_line(c, h.p[2], h.w[2]) < tol) return "the wrist centre lies on axis 3";
    ik.structure = 1;  // kernel_ik.h: parallel_23
    return "";
  }
  double worst;
  const V3 o = nearest_point({h.p[0], h.p[1]}, {h.w[0], h.w[1]}, worst);
  if (worst > tol) return "axes 1 and 2 do not meet and axes 2 and 3 are not parallel";
  if (revolute3 && (off_line(c, h.p[2], h.w[2]) < tol || off_line(o, h.p[2], h.w[2]) < tol))
    return "the wrist centre or the shoulder point lies on axis 3";
  ik.structure = 2;  // kernel_ik.h: intersecting_12
  ik.prismatic3 = !revolute3;
  for (int i = 0; i < 3; ++i) ik.o[i] = o[i];
  return "";
}

/// Why the arm has no spherical wrist, or "" (and its centre in c).
std::string spherical_wrist(const Home& h, double tol, const IkStructure& ik, V3& c) {
  if (!ik.revolute[3] || !ik.revolute[4] || !ik.revolute[5])
    return "joints 4, 5 and 6 are not all revolute";
  if (parallel(h.w[3], h.w[4]) || parallel(h.w[4], h.w[5]))
    return "consecutive wrist axes are parallel";
  double worst;
  c = nearest_point({h.p[3], h.p[4], h.p[5]}, {h.w[3], h.w[4], h.w[5]}, worst);
  if (worst > tol)
    return fmt::format("axes 4, 5 and 6 do not meet in a point (by {:.3g} m)", worst);
  return "";
}

/// Why the arm is not of the UR family (all revolute; axes 2, 3 and 4 parallel and distinct;
/// axes 5 and 6 meeting in c, axis 5 perpendicular to axes 4 and 6), or "" (and the point in c).
std::string three_parallel(const Home& h, double tol, const IkStructure& ik, V3& c) {
  for (int k = 0; k < 6; ++k)
    if (!ik.revolute[k]) return "joints are not all revolute";
  if (!parallel(h.w[1], h.w[2]) || !parallel(h.w[1], h.w[3]))
    return "axes 2, 3 and 4 are not parallel";
  if (off_line(h.p[2], h.p[1], h.w[1]) < tol || off_line(h.p[3], h.p[2], h.w[2]) < tol)
    return "two of axes 2, 3 and 4 coincide";
  if (parallel(h.w[0], h.w[1])) return "axes 1 and 2 are parallel";
  if (std::fabs(h.w[4].dot(h.w[1])) > 1e-9 || std::fabs(h.w[4].dot(h.w[5])) > 1e-9)
    return "axis 5 is not perpendicular to axes 4 and 6";
  double worst;
  c = nearest_point({h.p[4], h.p[5]}, {h.w[4], h.w[5]}, worst);
  if (worst > tol) return fmt::format("axes 5 and 6 do not meet (by {:.3g} m)", worst);
  return "";
}

IkStructure numeric_only(const std::string& why) {
  IkStructure ik;
  ik.summary = "numeric only (" + why + ")";
  return ik;
}

/// A task-reduced arm's closed form (ik_subchain.hpp), or numeric only saying why.
IkStructure task_reduced(const Model& model, const Chain& chain) {
  IkStructure ik;
  ik.sub = subchain(evaluate_model(model));
  if (ik.sub.structure == 0)
    return numeric_only(fmt::format(
        "{} joint{}: closed forms are derived for six, the planar 2R and the PUMA's first three",
        chain.bodies.size(), chain.bodies.size() == 1 ? "" : "s"));
  int joint = 0;
  for (const Link& link : model.links) {
    if (link.joint == JointType::fixed) continue;
    ik.sub.lower[joint] = link.q_min.value_or(ik.sub.lower[joint]);
    ik.sub.upper[joint] = link.q_max.value_or(ik.sub.upper[joint]);
    ++joint;
  }
  Home h;
  const bool numbers = home_geometry(chain, h);
  ik.closed = ik.subchain = true;
  ik.summary = std::string(ik.sub.structure == ik::planar_2r
                               ? "closed form: planar 2R (task rows x, y)"
                               : "closed form: the PUMA's first three joints to the wrist centre "
                                 "(task rows x, y, z)") +
               (numbers ? "" : ", at the model file's parameter values");
  return ik;
}

}  // namespace

IkStructure ik_structure(const Model& model, const Chain& chain) {
  if (chain.bodies.size() == 2 || chain.bodies.size() == 3) return task_reduced(model, chain);
  if (chain.bodies.size() != 6)
    return numeric_only(fmt::format("{} joint{}: closed forms are derived for six",
                                    chain.bodies.size(), chain.bodies.size() == 1 ? "" : "s"));
  Home h;
  if (!home_geometry(chain, h)) return numeric_only("the geometry depends on named parameters");
  IkStructure ik;
  int joint = 0;
  for (const Link& link : model.links) {
    if (link.joint == JointType::fixed) continue;
    ik.revolute[joint] = link.joint == JointType::revolute;
    ik.lower[joint] = link.q_min.value_or(-std::numeric_limits<double>::infinity());
    ik.upper[joint] = link.q_max.value_or(std::numeric_limits<double>::infinity());
    ++joint;
  }
  double scale = std::max(1.0, h.Mp.norm());
  for (const V3& p : h.p) scale = std::max(scale, p.norm());
  const double tol = 1e-9 * scale;
  V3 c;
  const std::string wrist = spherical_wrist(h, tol, ik, c);
  if (wrist.empty()) {
    const std::string why = first_three(h, c, tol, ik);
    if (!why.empty()) return numeric_only("a spherical wrist, but " + why);
  } else {
    const std::string why = three_parallel(h, tol, ik, c);
    if (!why.empty())
      return numeric_only("no spherical wrist: " + wrist + "; not the UR family: " + why);
    ik.structure = 3;  // kernel_ik.h: parallel_234
  }
  ik.closed = true;
  ik.tolerance = tol;
  ik.summary = ik.structure == 1   ? "closed form: spherical wrist, axes 2 and 3 parallel"
               : ik.structure == 3 ? "closed form: axes 2, 3 and 4 parallel, axes 5 and 6 meet"
               : ik.prismatic3
                   ? "closed form: spherical wrist, axes 1 and 2 meet, joint 3 prismatic"
                   : "closed form: spherical wrist, axes 1 and 2 meet";
  for (int k = 0; k < 6; ++k)
    for (int i = 0; i < 3; ++i) ik.w[k][i] = h.w[k][i], ik.p[k][i] = h.p[k][i];
  // The vector the last turn moves: perpendicular to axis 6, or to axes 2-4 (kernel_ik.h).
  const V3 v =
      ik.structure == 3 ? h.w[1].cross(h.w[0]).normalized() : h.w[4].cross(h.w[5]).normalized();
  for (int i = 0; i < 3; ++i) {
    ik.c[i] = c[i], ik.Mp[i] = h.Mp[i], ik.v[i] = v[i];
    for (int j = 0; j < 3; ++j) ik.MR[3 * i + j] = h.MR(i, j);
  }
  return ik;
}

namespace {

std::string literal(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return double_literal(x == 0 ? 0.0 : x);  // no -0.0 from rounding
}

template <class Range>
std::string list(const Range& values) {
  std::string out = "{";
  for (const auto& v : values) out += (out.size() > 1 ? ", " : "") + literal(v);
  return out + "}";
}

std::string rows(const std::array<std::array<double, 3>, 6>& m) {
  std::string out = "{";
  for (const auto& r : m) out += (out.size() > 1 ? ",\n     " : "") + list(r);
  return out + "}";
}

/// What follows a kernel's constant: the anonymous namespace closes, the entry point opens.
constexpr const char* kernel_opening = R"(}  // namespace

void inverse_kinematics(const double* pose, const double* /*free_joints*/, double* solutions,
                        int* out_count, int* flags) {
)";

/// The kernel of a task-reduced arm: its SubChain constant and solve_subchain.
std::string subchain_source(const IkStructure& ik) {
  const ik::SubChain& s = ik.sub;
  return fmt::format(
      R"(// The closed form of the task-reduced arm (kernel_ik.h): {summary}.
constexpr double inf = std::numeric_limits<double>::infinity();
constexpr dhgen::ik::SubChain ik_subchain = {{
    {structure},
    {a1}, {a2},  // planar 2R: a1, a2
    {h}, {g}, {k}, {L}, {beta},  // PUMA-3: h, g, k, L, beta
    {offset},
    {lower},
    {upper},
    {tolerance}}};

{opening}  dhgen::ik::solve_subchain(ik_subchain, pose, solutions, out_count, flags);
}}
)",
      fmt::arg("summary", ik.summary), fmt::arg("structure", s.structure),
      fmt::arg("opening", kernel_opening), fmt::arg("a1", literal(s.a1)),
      fmt::arg("a2", literal(s.a2)), fmt::arg("h", literal(s.h)), fmt::arg("g", literal(s.g)),
      fmt::arg("k", literal(s.k)), fmt::arg("L", literal(s.L)), fmt::arg("beta", literal(s.beta)),
      fmt::arg("offset", list(s.offset)), fmt::arg("lower", list(s.lower)),
      fmt::arg("upper", list(s.upper)), fmt::arg("tolerance", literal(s.tolerance)));
}

}  // namespace

std::string ik_source(const IkStructure& ik) {
  if (ik.subchain) return subchain_source(ik);
  std::string revolute = "{";
  for (bool r : ik.revolute)
    revolute += std::string(revolute.size() > 1 ? ", " : "") + (r ? "true" : "false");
  revolute += "}";
  return fmt::format(
      R"(// The arm at q = 0 for the closed-form inverse kinematics (kernel_ik.h): {summary}.
constexpr double inf = std::numeric_limits<double>::infinity();
constexpr dhgen::ik::Geometry ik_geometry = {{
    {structure}, {prismatic3},
    // joint axes
    {w},
    // a point on each
    {p},
    {c},  // wrist centre (axes 2-4 parallel: where axes 5 and 6 meet)
    {o},  // where axes 1 and 2 meet
    {MR},
    {Mp},
    {v},
    {revolute},
    {lower},
    {upper},
    {tolerance}}};

{opening}  dhgen::ik::solve(
      ik_geometry, pose, solutions, out_count, flags,
      [](const double* q, const double* s, const double* c, double* out) {{
        fk_sincos(q, s, c, nullptr, out);
      }},
      [](const double* q, const double* s, const double* c, double* out) {{
        jacobian_geometric_sincos(q, s, c, nullptr, out);
      }});
}}
)",
      fmt::arg("summary", ik.summary), fmt::arg("structure", ik.structure),
      fmt::arg("opening", kernel_opening), fmt::arg("prismatic3", ik.prismatic3 ? "true" : "false"),
      fmt::arg("w", rows(ik.w)), fmt::arg("p", rows(ik.p)), fmt::arg("c", list(ik.c)),
      fmt::arg("o", list(ik.o)), fmt::arg("MR", list(ik.MR)), fmt::arg("Mp", list(ik.Mp)),
      fmt::arg("v", list(ik.v)), fmt::arg("revolute", revolute), fmt::arg("lower", list(ik.lower)),
      fmt::arg("upper", list(ik.upper)), fmt::arg("tolerance", literal(ik.tolerance)));
}

}  // namespace dhgen
