// Rotation matrices and attitude kinematics (thesis §2.2.3, §2.4.1).
// Templated on the scalar: the equations of motion run on doubles and on
// dual numbers (linearization.hpp), the slow test path (tests/cpp) on nested ones.
#pragma once
#include <Eigen/Dense>
#include <cmath>

namespace orbiflex {

template <class S> using Vec3 = Eigen::Matrix<S, 3, 1>;
template <class S> using Mat3 = Eigen::Matrix<S, 3, 3>;

template <class S> Mat3<S> rotX(const S& a) {
  using std::cos; using std::sin;
  Mat3<S> r; r << S(1), S(0), S(0), S(0), cos(a), -sin(a), S(0), sin(a), cos(a);
  return r;
}
template <class S> Mat3<S> rotY(const S& a) {
  using std::cos; using std::sin;
  Mat3<S> r; r << cos(a), S(0), sin(a), S(0), S(1), S(0), -sin(a), S(0), cos(a);
  return r;
}
template <class S> Mat3<S> rotZ(const S& a) {
  using std::cos; using std::sin;
  Mat3<S> r; r << cos(a), -sin(a), S(0), sin(a), cos(a), S(0), S(0), S(0), S(1);
  return r;
}

// Eq. (2.30a): rotation about X, then Y, then Z of the parent; maps child-frame
// components to parent-frame components.
template <class S> Mat3<S> orientationXYZ(const Vec3<S>& angle) {
  return rotZ(angle(2)) * rotY(angle(1)) * rotX(angle(0));
}

// Eq. (2.2): omega = E(roll, yaw) * (pitch_rate + theta_dot, roll_rate, yaw_rate),
// components in F_c. Columns belong to pitch, roll, yaw.
template <class S> Mat3<S> eulerRateMatrix(const S& roll, const S& yaw) {
  using std::cos; using std::sin;
  Mat3<S> e;
  e << cos(roll) * cos(yaw), -sin(yaw), S(0),
       -sin(roll),            S(0),      S(1),
       cos(roll) * sin(yaw),  cos(yaw),  S(0);
  return e;
}

// Time derivative of eulerRateMatrix (its pitch column's rate is included
// through roll and yaw only, since E does not depend on pitch).
template <class S> Mat3<S> eulerRateMatrixDot(const S& roll, const S& yaw, const S& rollRate, const S& yawRate) {
  using std::cos; using std::sin;
  const S cr = cos(roll), sr = sin(roll), cy = cos(yaw), sy = sin(yaw);
  Mat3<S> d;
  d << -sr * cy * rollRate - cr * sy * yawRate, -cy * yawRate, S(0),
       -cr * rollRate,                          S(0),          S(0),
       -sr * sy * rollRate + cr * cy * yawRate, -sy * yawRate, S(0);
  return d;
}

// Attitude of F_c (= F_p) in the orbital frame: pitch about X_s, roll about
// Z_1, yaw about Y_2 (Fig. 2-4); maps F_c components to F_s components.
template <class S> Mat3<S> attitudeMatrix(const S& pitch, const S& roll, const S& yaw) {
  return rotX(pitch) * rotZ(roll) * rotY(yaw);
}

// Rotation about a body's own axis 0, 1 or 2.
template <class S> Mat3<S> rotAxis(int axis, const S& a) {
  return axis == 0 ? rotX(a) : axis == 1 ? rotY(a) : rotZ(a);
}

// Eq. (2.39): direction cosines of the local vertical (along R_cm) in F_c.
template <class S> Vec3<S> localVertical(const S& pitch, const S& roll, const S& yaw) {
  using std::cos; using std::sin;
  return Vec3<S>(cos(pitch) * sin(roll) * cos(yaw) + sin(pitch) * sin(yaw),
                 cos(pitch) * cos(roll),
                 cos(pitch) * sin(roll) * sin(yaw) - sin(pitch) * cos(yaw));
}

template <class S> Mat3<S> skew(const Vec3<S>& v) {
  Mat3<S> s;
  s << S(0), -v(2), v(1), v(2), S(0), -v(0), -v(1), v(0), S(0);
  return s;
}

// For Y = ∫ v u^T dm this is ∫ u × v dm (components: Y32-Y23, Y13-Y31, Y21-Y12).
template <class S> Vec3<S> axial(const Mat3<S>& y) {
  return Vec3<S>(y(2, 1) - y(1, 2), y(0, 2) - y(2, 0), y(1, 0) - y(0, 1));
}

}  // namespace orbiflex
