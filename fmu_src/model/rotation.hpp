// Rotation matrices and attitude kinematics (thesis §2.2.3, §2.4.1).
// Templated on the scalar: the equations of motion run on doubles and on
// dual numbers (linearization.hpp), the slow test path (tests/cpp) on nested ones.
#pragma once
#include <Eigen/Dense>
#include <cmath>

namespace orbiflex {

template <class S> using Vec3 = Eigen::Matrix<S, 3, 1>;
template <class S> using Mat3 = Eigen::Matrix<S, 3, 3>;

// Elementary rotations from the cosine and sine of the angle, or from the angle.
template <class S> Mat3<S> rotX(const S& c, const S& s) {
  Mat3<S> r; r << S(1), S(0), S(0), S(0), c, -s, S(0), s, c;
  return r;
}
template <class S> Mat3<S> rotY(const S& c, const S& s) {
  Mat3<S> r; r << c, S(0), s, S(0), S(1), S(0), -s, S(0), c;
  return r;
}
template <class S> Mat3<S> rotZ(const S& c, const S& s) {
  Mat3<S> r; r << c, -s, S(0), s, c, S(0), S(0), S(0), S(1);
  return r;
}
template <class S> Mat3<S> rotX(const S& a) { using std::cos; using std::sin; return rotX(S(cos(a)), S(sin(a))); }
template <class S> Mat3<S> rotY(const S& a) { using std::cos; using std::sin; return rotY(S(cos(a)), S(sin(a))); }
template <class S> Mat3<S> rotZ(const S& a) { using std::cos; using std::sin; return rotZ(S(cos(a)), S(sin(a))); }

// Cosines and sines of the attitude angles (pitch, roll, yaw), each formed once for the
// attitude matrix, E and its rate.
template <class S> struct AttitudeTrig {
  S cp, sp, cr, sr, cy, sy;
  AttitudeTrig(const S& pitch, const S& roll, const S& yaw) {
    using std::cos; using std::sin;
    cp = cos(pitch), sp = sin(pitch), cr = cos(roll), sr = sin(roll), cy = cos(yaw), sy = sin(yaw);
  }
};

// Eq. (2.30a): rotation about X, then Y, then Z of the parent; maps child-frame
// components to parent-frame components.
template <class S> Mat3<S> orientationXYZ(const Vec3<S>& angle) {
  return rotZ(angle(2)) * rotY(angle(1)) * rotX(angle(0));
}

// Eq. (2.2): omega = E(roll, yaw) * (pitch_rate + theta_dot, roll_rate, yaw_rate),
// components in F_c. Columns belong to pitch, roll, yaw.
template <class S> Mat3<S> eulerRateMatrix(const AttitudeTrig<S>& t) {
  Mat3<S> e;
  e << t.cr * t.cy, -t.sy, S(0),
       -t.sr,       S(0),  S(1),
       t.cr * t.sy, t.cy,  S(0);
  return e;
}
template <class S> Mat3<S> eulerRateMatrix(const S& roll, const S& yaw) {
  return eulerRateMatrix(AttitudeTrig<S>(S(0), roll, yaw));
}

// Time derivative of eulerRateMatrix (its pitch column's rate is included
// through roll and yaw only, since E does not depend on pitch).
template <class S> Mat3<S> eulerRateMatrixDot(const AttitudeTrig<S>& t, const S& rollRate, const S& yawRate) {
  const S &cr = t.cr, &sr = t.sr, &cy = t.cy, &sy = t.sy;
  Mat3<S> d;
  d << -sr * cy * rollRate - cr * sy * yawRate, -cy * yawRate, S(0),
       -cr * rollRate,                          S(0),          S(0),
       -sr * sy * rollRate + cr * cy * yawRate, -sy * yawRate, S(0);
  return d;
}
template <class S> Mat3<S> eulerRateMatrixDot(const S& roll, const S& yaw, const S& rollRate, const S& yawRate) {
  return eulerRateMatrixDot(AttitudeTrig<S>(S(0), roll, yaw), rollRate, yawRate);
}

// Attitude of F_c (= F_p) in the orbital frame: pitch about X_s, roll about
// Z_1, yaw about Y_2 (Fig. 2-4); maps F_c components to F_s components.
template <class S> Mat3<S> attitudeMatrix(const AttitudeTrig<S>& t) {
  return rotX(t.cp, t.sp) * rotZ(t.cr, t.sr) * rotY(t.cy, t.sy);
}
template <class S> Mat3<S> attitudeMatrix(const S& pitch, const S& roll, const S& yaw) {
  return attitudeMatrix(AttitudeTrig<S>(pitch, roll, yaw));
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

namespace orbiflex {

// Unit quaternion q = (w, x, y, z) of F_c relative to F_s: the rotation matrix
// that maps F_c components to F_s components, as attitudeMatrix() does. The
// quaternion is normalized here, so a drift of its norm never reaches the
// physics (its rate, quaternionRate, keeps the norm constant analytically).
template <class S, class Q> Mat3<S> quaternionMatrix(const Q& q) {
  using std::sqrt;
  const S inv = S(1.0) / sqrt(q(0) * q(0) + q(1) * q(1) + q(2) * q(2) + q(3) * q(3));
  const S w = q(0) * inv, x = q(1) * inv, y = q(2) * inv, z = q(3) * inv;
  Mat3<S> c;
  c << 1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y),
       2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x),
       2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y);
  return c;
}

// q_dot = 1/2 q ⊗ (0, omega), omega in F_c: the quaternion's kinematics.
// q . q_dot = 0, so the norm is an exact invariant of these equations.
template <class S, class Q, class W> Eigen::Matrix<S, 4, 1> quaternionRate(const Q& q, const W& omega) {
  Eigen::Matrix<S, 4, 1> r;
  r << -q(1) * omega(0) - q(2) * omega(1) - q(3) * omega(2),
        q(0) * omega(0) + q(2) * omega(2) - q(3) * omega(1),
        q(0) * omega(1) + q(3) * omega(0) - q(1) * omega(2),
        q(0) * omega(2) + q(1) * omega(1) - q(2) * omega(0);
  return 0.5 * r;
}

// Quaternion (w, x, y, z) of a rotation matrix (Shepperd's method: the
// largest of w, x, y, z first, so no division by a small number), w >= 0.
inline Eigen::Vector4d matrixQuaternion(const Eigen::Matrix3d& c) {
  const double tr = c.trace();
  const Eigen::Vector4d big(tr, c(0, 0), c(1, 1), c(2, 2));
  int i;
  big.maxCoeff(&i);
  Eigen::Vector4d q;
  if (i == 0) {
    q << 1.0 + tr, c(2, 1) - c(1, 2), c(0, 2) - c(2, 0), c(1, 0) - c(0, 1);
  } else if (i == 1) {
    q << c(2, 1) - c(1, 2), 1.0 + 2.0 * c(0, 0) - tr, c(0, 1) + c(1, 0), c(0, 2) + c(2, 0);
  } else if (i == 2) {
    q << c(0, 2) - c(2, 0), c(0, 1) + c(1, 0), 1.0 + 2.0 * c(1, 1) - tr, c(1, 2) + c(2, 1);
  } else {
    q << c(1, 0) - c(0, 1), c(0, 2) + c(2, 0), c(1, 2) + c(2, 1), 1.0 + 2.0 * c(2, 2) - tr;
  }
  q.normalize();
  return q(0) < 0 ? Eigen::Vector4d(-q) : q;
}

// Pitch, roll, yaw of an attitude matrix C = Rx(pitch) Rz(roll) Ry(yaw):
// C01 = -sin roll, (C00, C02) = cos roll (cos yaw, sin yaw),
// (C11, C21) = cos roll (cos pitch, sin pitch). Roll in [-pi/2, pi/2].
template <class S> Vec3<S> eulerAngles(const Mat3<S>& c) {
  using std::atan2; using std::sqrt;
  return Vec3<S>(atan2(c(2, 1), c(1, 1)), atan2(-c(0, 1), sqrt(c(0, 0) * c(0, 0) + c(0, 2) * c(0, 2))),
                 atan2(c(0, 2), c(0, 0)));
}

}  // namespace orbiflex
