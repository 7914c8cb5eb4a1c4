// Symbolic 3-vectors and 3x3 matrices: the one small algebra the chain builder (chain.cpp)
// and every algorithm (algorithms.hpp) share. Each component an operation forms goes through
// the Policy the Algebra was given (policy.hpp), so the same formulas serve exact constants,
// straight-line programs and closed forms.
#pragma once

#include <ginac/ginac.h>

#include <array>

#include "policy.hpp"

namespace dhgen {

using Vec3 = std::array<GiNaC::ex, 3>;
using Mat3 = std::array<Vec3, 3>;  // rows

Mat3 identity3();
bool is_identity(const Mat3& m);
Mat3 transpose(const Mat3& m);
/// [v x], the matrix of the cross product with v.
Mat3 skew(const Vec3& v);
/// Column j of m.
Vec3 column(const Mat3& m, int j);

class Algebra {
 public:
  explicit Algebra(Policy& policy) : policy_(policy) {}

  /// `e` as the policy keeps it.
  GiNaC::ex reduce(const GiNaC::ex& e) { return policy_.reduce(e); }
  Vec3 reduce(const Vec3& v) { return {reduce(v[0]), reduce(v[1]), reduce(v[2])}; }

  Vec3 add(const Vec3& a, const Vec3& b);
  Vec3 scale(const GiNaC::ex& k, const Vec3& a);
  Vec3 cross(const Vec3& a, const Vec3& b);
  GiNaC::ex dot(const Vec3& a, const Vec3& b);
  /// m v and m^T v.
  Vec3 mul(const Mat3& m, const Vec3& v);
  Vec3 mul_transposed(const Mat3& m, const Vec3& v);
  /// a b
  Mat3 mul(const Mat3& a, const Mat3& b);
  /// Rot_z v and Rot_z^T v for the rotation with cosine c and sine s.
  Vec3 rot_z(const GiNaC::ex& c, const GiNaC::ex& s, const Vec3& v);
  Vec3 rot_z_transposed(const GiNaC::ex& c, const GiNaC::ex& s, const Vec3& v);

  Policy& policy() { return policy_; }

 private:
  Policy& policy_;
};

}  // namespace dhgen
