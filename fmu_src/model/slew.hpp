// Prescribed slew of an appendage relative to its parent (thesis §4.4):
// the sine ramp of Eq. (4.4), written in time, or a table of (time, angle)
// interpolated by quintic Hermite segments through the knot rates and
// accelerations of a clamped cubic spline, with zero rate and acceleration at
// both ends, so that the angle, its rate and its acceleration are continuous
// everywhere (C2), including where the slew starts and stops.
#pragma once
#include "constants.hpp"

#include <cmath>
#include <vector>

namespace orbiflex {

// The real value of a scalar; automatic-differentiation types overload it.
inline double scalarValue(double x) { return x; }

struct SlewSpec {
  bool active = false;
  int axis = 1;               // 0, 1, 2: the body's own X, Y, Z
  bool table = false;         // false: sine ramp (or linear)
  bool linear = false;        // constant rate (deployment at the thesis's constant velocity, §4.5)
  double angle = 0;           // rad, sine ramp amplitude
  double duration = 0;        // s
  double start = 0;           // s
  std::vector<double> times, angles;  // table rows (s, rad)
};

class SlewProfile {
 public:
  SlewProfile() = default;
  explicit SlewProfile(const SlewSpec& spec);  // throws std::invalid_argument

  // Angle at time t (any differentiable scalar: the test path passes dual numbers).
  template <class S> S angle(const S& t) const;
  double rate(double t) const;
  double acceleration(double t) const;

 private:
  SlewSpec spec_;
  std::vector<std::vector<double>> c_;  // quintic coefficients per segment, in (t - t_i)
  int segment(double t) const;
};

template <class S> S SlewProfile::angle(const S& t) const {
  using std::sin;
  const double tv = scalarValue(t);
  if (!spec_.table) {
    if (tv <= spec_.start) return S(0.0);
    if (tv >= spec_.start + spec_.duration) return S(spec_.angle);
    const S tau = (t - spec_.start) * (1.0 / spec_.duration);
    if (spec_.linear) return spec_.angle * tau;
    // Eq. (4.4): A [tau - sin(2 pi tau) / (2 pi)]
    return spec_.angle * (tau - sin(2.0 * kPi * tau) * (1.0 / (2.0 * kPi)));
  }
  if (tv <= spec_.times.front()) return S(spec_.angles.front());
  if (tv >= spec_.times.back()) return S(spec_.angles.back());
  const int i = segment(tv);
  const std::vector<double>& c = c_[i];
  const S h = t - spec_.times[i];
  return c[0] + h * (c[1] + h * (c[2] + h * (c[3] + h * (c[4] + h * c[5]))));
}

}  // namespace orbiflex
