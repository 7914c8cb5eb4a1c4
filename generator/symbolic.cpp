#include "symbolic.hpp"

namespace dhgen {

using GiNaC::ex;

Mat3 identity3() { return {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}}; }

bool is_identity(const Mat3& m) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (!m[i][j].is_equal(i == j ? 1 : 0)) return false;
  return true;
}

Mat3 transpose(const Mat3& m) {
  Mat3 t;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) t[i][j] = m[j][i];
  return t;
}

Mat3 skew(const Vec3& v) {
  return {Vec3{0, -v[2], v[1]}, Vec3{v[2], 0, -v[0]}, Vec3{-v[1], v[0], 0}};
}

Vec3 column(const Mat3& m, int j) { return {m[0][j], m[1][j], m[2][j]}; }

Vec3 Algebra::add(const Vec3& a, const Vec3& b) {
  return reduce(Vec3{a[0] + b[0], a[1] + b[1], a[2] + b[2]});
}

Vec3 Algebra::scale(const ex& k, const Vec3& a) {
  return reduce(Vec3{k * a[0], k * a[1], k * a[2]});
}

Vec3 Algebra::cross(const Vec3& a, const Vec3& b) {
  return reduce(
      Vec3{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]});
}

ex Algebra::dot(const Vec3& a, const Vec3& b) {
  return reduce(a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
}

Vec3 Algebra::mul(const Mat3& m, const Vec3& v) {
  return reduce(Vec3{m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
                     m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
                     m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]});
}

Vec3 Algebra::mul_transposed(const Mat3& m, const Vec3& v) {
  return reduce(Vec3{m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
                     m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
                     m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2]});
}

Mat3 Algebra::mul(const Mat3& a, const Mat3& b) {
  Mat3 out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      out[i][j] = reduce(a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j]);
  return out;
}

Vec3 Algebra::rot_z(const ex& c, const ex& s, const Vec3& v) {
  return reduce(Vec3{c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]});
}

Vec3 Algebra::rot_z_transposed(const ex& c, const ex& s, const Vec3& v) {
  return reduce(Vec3{c * v[0] + s * v[1], -s * v[0] + c * v[1], v[2]});
}

}  // namespace dhgen
