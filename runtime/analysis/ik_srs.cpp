// The S-R-S closed form of ik_redundant.hpp (docs/methods.md §3, "Redundant arms"): the
// structure from the kernels at q = 0, the class and arm angle of a configuration, and the
// configurations of a pose at a given arm angle, by the geometric subproblems of
// templates/abi/kernel_ik.h.
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>

#include "analysis/ik_detail.hpp"
#include "analysis/ik_redundant.hpp"
#include "kernel_abi.h"
#include "kernel_sincos.h"  // dhgen::trig, which kernel_ik.h uses (as generated sources order them)
#include "kernel_ik.h"

namespace dhgen {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::VectorXd;
using ik_detail::pi;

Matrix3d rotation(const Vector3d& w, double angle) {
  return Eigen::AngleAxisd(angle, w).toRotationMatrix();
}

/// The point nearest the three lines (w_k, p_k) and its largest distance from them.
Vector3d meeting_point(const Vector3d* w, const Vector3d* p, double& miss) {
  Matrix3d A = Matrix3d::Zero();
  Vector3d b = Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    const Matrix3d P = Matrix3d::Identity() - w[k] * w[k].transpose();
    A += P, b += P * p[k];
  }
  const Vector3d c = A.fullPivLu().solve(b);
  miss = 0;
  for (int k = 0; k < 3; ++k) miss = std::max(miss, (w[k].cross(c - p[k])).norm());
  return c;
}

/// The angle turning v about w onto u (kernel_ik.h subproblem 1); 0 when either is along w.
double turn_angle(const Vector3d& w, const Vector3d& v, const Vector3d& u) {
  ik::SinCos sc;
  ik::turn(w.data(), v.data(), u.data(), 1e-12, sc);
  return std::atan2(sc.s, sc.c);
}

/// Some unit vector perpendicular to w.
Vector3d perpendicular(const Vector3d& w) {
  const Vector3d a = std::abs(w.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
  return w.cross(a).normalized();
}

/// The reference direction of the arm angle about û: w1 without its û part, or the base x axis
/// where w1 is along û (docs/methods.md §3).
Vector3d reference(const SrsGeometry& g, const Vector3d& u) {
  Vector3d r = g.w[0] - u * u.dot(g.w[0]);
  if (r.norm() < 1e-9) r = Vector3d::UnitX() - u * u.x();
  return r.normalized();
}

/// R(w_a, t_a) R(w_b, t_b) R(w_c, t_c) = R for the three axes a, b, b + 1 of a spherical group:
/// subproblem 2 takes w_c to R w_c, then subproblem 1 fixes t_c. At most two triples.
int spherical(const SrsGeometry& g, int a, const Matrix3d& R, double (*t)[3]) {
  const Vector3d &wa = g.w[a], &wb = g.w[a + 1], &wc = g.w[a + 2];
  const Vector3d target = R * wc;
  ik::SinCos roots[2][2];
  bool free_first[2];
  double excess = 0;
  const int count = ik::two_axes(wa.data(), wb.data(), wc.data(), target.data(), 1e-9, 1e-12, roots,
                                 free_first, excess);
  const Vector3d v = perpendicular(wc);
  for (int i = 0; i < count; ++i) {
    t[i][0] = std::atan2(roots[i][0].s, roots[i][0].c);
    t[i][1] = std::atan2(roots[i][1].s, roots[i][1].c);
    const Matrix3d Rab = rotation(wa, t[i][0]) * rotation(wb, t[i][1]);
    t[i][2] = turn_angle(wc, v, Rab.transpose() * R * v);
  }
  return count;
}

/// q wrapped into (−π, π], then shifted by a whole turn into the limits where that fits.
bool within_limits(const JointLimits& limits, VectorXd& q) {
  for (int j = 0; j < q.size(); ++j) {
    q[j] = ik::wrap(q[j]);
    if (limits.lower.size() != 0 && !ik::shift_into(q[j], limits.lower[j], limits.upper[j]))
      return false;
  }
  return true;
}

/// The shoulder's rotation R1 R2 R3 that takes the elbow-turned wrist X onto the wrist's target
/// t, with the elbow at arm angle ψ: frames (x̂, ê, x̂ × ê) of X and the elbow at the shoulder's
/// zero onto (û, ê', û × ê'), ê' at ψ from the reference about û. False where the elbow lies on
/// the line S–X (the arm angle is undefined).
bool shoulder_rotation(const SrsGeometry& g, const Vector3d& X, const Vector3d& t, double psi,
                       Matrix3d& R) {
  const Vector3d x = (X - g.shoulder).normalized(), u = (t - g.shoulder).normalized();
  Vector3d e = g.elbow - g.shoulder;
  e -= x * x.dot(e);
  if (e.norm() <= g.tolerance) return false;
  e.normalize();
  const Vector3d r = reference(g, u);
  const Vector3d f = std::cos(psi) * r + std::sin(psi) * u.cross(r);
  Matrix3d A, B;
  A << x, e, x.cross(e);
  B << u, f, u.cross(f);
  R = B * A.transpose();
  return true;
}

}  // namespace

std::string to_string(const SrsClass& c) {
  const auto sign = [](int s) { return s < 0 ? "-" : "+"; };
  return std::string("S") + sign(c.shoulder) + "E" + sign(c.elbow) + "W" + sign(c.wrist);
}

SrsClass srs_class(const SrsGeometry& g, const VectorXd& q) {
  const auto sign = [&](int k, int i) { return std::sin(q[k] - g.aligned[i]) < 0 ? -1 : 1; };
  return {sign(1, 0), sign(3, 1), sign(5, 2)};
}

double arm_angle(const SrsGeometry& g, const VectorXd& q) {
  Matrix3d R = Matrix3d::Identity();
  for (int k = 0; k < 3; ++k) R *= rotation(g.w[k], q[k]);
  const Vector3d X = rotation(g.w[3], q[3]) * (g.wrist - g.p[3]) + g.p[3];
  const Vector3d u = (R * (X - g.shoulder)).normalized();
  Vector3d e = R * (g.elbow - g.shoulder);
  e -= u * u.dot(e);
  if (e.norm() <= g.tolerance) return std::numeric_limits<double>::quiet_NaN();
  const Vector3d r = reference(g, u);
  return std::atan2(u.dot(r.cross(e)), r.dot(e));
}

std::vector<VectorXd> srs_configurations(const SrsGeometry& g, const Matrix3d& R_target,
                                         const Vector3d& p_target, double psi) {
  const Matrix3d RG = R_target * g.MR.transpose();
  const Vector3d t = RG * (g.wrist - g.Mp) + p_target;  // W's target: G W0, G = T M⁻¹
  ik::SinCos elbows[2];
  double excess = 0;
  const int n_elbow =
      ik::to_distance(g.w[3].data(), g.p[3].data(), g.wrist.data(), g.shoulder.data(),
                      (t - g.shoulder).norm(), g.tolerance, elbows, excess);
  std::vector<VectorXd> out;
  for (int e = 0; e < n_elbow; ++e) {
    VectorXd q(7);
    q[3] = std::atan2(elbows[e].s, elbows[e].c);
    const Matrix3d R4 = rotation(g.w[3], q[3]);
    Matrix3d Rs;
    if (!shoulder_rotation(g, R4 * (g.wrist - g.p[3]) + g.p[3], t, psi, Rs)) continue;
    double shoulders[2][3], wrists[2][3];
    const int n_shoulder = spherical(g, 0, Rs, shoulders);
    for (int s = 0; s < n_shoulder; ++s) {
      const Matrix3d R14 = rotation(g.w[0], shoulders[s][0]) * rotation(g.w[1], shoulders[s][1]) *
                           rotation(g.w[2], shoulders[s][2]) * R4;
      const int n_wrist = spherical(g, 4, R14.transpose() * RG, wrists);
      for (int w = 0; w < n_wrist; ++w) {
        for (int k = 0; k < 3; ++k) q[k] = shoulders[s][k], q[4 + k] = wrists[w][k];
        VectorXd in = q;
        if (within_limits(g.limits, in)) out.push_back(in);
      }
    }
  }
  return out;
}

SrsStructure find_srs(const Model& model, const Kernels& kernels) {
  SrsStructure out;
  const int n = kernels.dof();
  if (n != 7) return out.why = std::to_string(n) + " joints, not 7", out;
  for (int j = 0; j < n; ++j)
    if (ik_detail::joint_types(model)[j] != JointType::revolute)
      return out.why = "joint " + std::to_string(j + 1) + " is not revolute", out;
  const VectorXd zero = VectorXd::Zero(n);
  const Eigen::MatrixXd J = kernels.Jgeo(zero);
  SrsGeometry g;
  g.MR = kernels.orientation(zero), g.Mp = kernels.position(zero);
  double size = g.Mp.norm();
  for (int k = 0; k < n; ++k) {
    g.w[k] = J.block<3, 1>(3, k).normalized();
    g.p[k] = g.Mp + g.w[k].cross(J.block<3, 1>(0, k));  // v = w × (e − p): the axis's point
    size = std::max(size, g.p[k].norm());
  }
  g.tolerance = 1e-9 * std::max(size, 1.0);
  double miss_s = 0, miss_w = 0;
  g.shoulder = meeting_point(g.w, g.p, miss_s);
  g.wrist = meeting_point(g.w + 4, g.p + 4, miss_w);
  if (miss_s > g.tolerance) return out.why = "axes 1, 2, 3 do not meet in a point", out;
  if (miss_w > g.tolerance) return out.why = "axes 5, 6, 7 do not meet in a point", out;
  for (int k : {0, 1, 4, 5})
    if (std::abs(g.w[k].dot(g.w[k + 1])) > 1 - 1e-9)
      return out.why = "axes " + std::to_string(k + 1) + " and " + std::to_string(k + 2) +
                       " are parallel",
             out;
  const Vector3d &w4 = g.w[3], &p4 = g.p[3];
  g.elbow = p4 + w4 * w4.dot(g.shoulder - p4);
  if ((g.elbow - g.shoulder).norm() <= g.tolerance || w4.cross(g.wrist - p4).norm() <= g.tolerance)
    return out.why = "axis 4 passes through the shoulder or the wrist", out;
  // β4: |R4 r − s|² = E − 2 (A cos q4 + B sin q4) is largest at (cos, sin) ∝ −(A, B).
  const Vector3d r = g.wrist - p4, s = g.shoulder - p4;
  const double A = r.dot(s) - w4.dot(r) * w4.dot(s), B = w4.cross(r).dot(s);
  g.aligned[0] = turn_angle(g.w[1], g.w[2], g.w[0]);
  g.aligned[1] = std::atan2(-B, -A);
  g.aligned[2] = turn_angle(g.w[5], g.w[6], g.w[4]);
  g.limits = joint_limits(model);
  out.geometry = g;
  return out;
}

}  // namespace dhgen
