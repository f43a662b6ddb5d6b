#include "slew.hpp"

#include <stdexcept>
#include <string>

namespace orbiflex {

SlewProfile::SlewProfile(const SlewSpec& spec) : spec_(spec) {
  if (!spec.table) {
    if (!(spec.duration > 0)) throw std::invalid_argument("slew.duration must be > 0 (got " + std::to_string(spec.duration) + ")");
    return;
  }
  const auto& t = spec.times;
  const auto& y = spec.angles;
  const int n = static_cast<int>(t.size());
  if (n < 2 || y.size() != t.size()) throw std::invalid_argument("slew.table needs at least 2 rows of (time, angle)");
  for (int i = 1; i < n; ++i)
    if (!(t[i] > t[i - 1])) throw std::invalid_argument("slew.table times must increase strictly");
  // Clamped cubic spline (zero rate at both ends): solve the tridiagonal system
  // for its knot accelerations m_i (Thomas algorithm).
  std::vector<double> h(n - 1), a(n), b(n), c(n), d(n), m(n);
  for (int i = 0; i < n - 1; ++i) h[i] = t[i + 1] - t[i];
  b[0] = 2 * h[0];
  c[0] = h[0];
  d[0] = 6 * ((y[1] - y[0]) / h[0]);
  for (int i = 1; i < n - 1; ++i) {
    a[i] = h[i - 1];
    b[i] = 2 * (h[i - 1] + h[i]);
    c[i] = h[i];
    d[i] = 6 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]);
  }
  a[n - 1] = h[n - 2];
  b[n - 1] = 2 * h[n - 2];
  d[n - 1] = -6 * ((y[n - 1] - y[n - 2]) / h[n - 2]);
  for (int i = 1; i < n; ++i) {
    const double w = a[i] / b[i - 1];
    b[i] -= w * c[i - 1];
    d[i] -= w * d[i - 1];
  }
  m[n - 1] = d[n - 1] / b[n - 1];
  for (int i = n - 2; i >= 0; --i) m[i] = (d[i] - c[i] * m[i + 1]) / b[i];
  // Knot rates of that spline; rest at both ends.
  std::vector<double> v(n, 0.0);
  for (int i = 1; i < n - 1; ++i) v[i] = (y[i + 1] - y[i]) / h[i] - h[i] * (2 * m[i] + m[i + 1]) / 6;
  m[0] = m[n - 1] = 0.0;
  // Quintic Hermite segment matching (angle, rate, acceleration) at both knots.
  for (int i = 0; i < n - 1; ++i) {
    const double H = h[i], dy = y[i + 1] - y[i], v0 = v[i], v1 = v[i + 1], a0 = m[i], a1 = m[i + 1];
    c_.push_back({y[i], v0, a0 / 2,
                  (20 * dy - (8 * v1 + 12 * v0) * H - (3 * a0 - a1) * H * H) / (2 * H * H * H),
                  (-30 * dy + (14 * v1 + 16 * v0) * H + (3 * a0 - 2 * a1) * H * H) / (2 * H * H * H * H),
                  (12 * dy - 6 * (v1 + v0) * H - (a0 - a1) * H * H) / (2 * H * H * H * H * H)});
  }
}

int SlewProfile::segment(double t) const {
  int i = 0;
  while (i + 2 < static_cast<int>(spec_.times.size()) && t >= spec_.times[i + 1]) ++i;
  return i;
}

double SlewProfile::rate(double t) const {
  if (!spec_.table) {
    if (t <= spec_.start || t >= spec_.start + spec_.duration) return 0.0;
    if (spec_.linear) return spec_.angle / spec_.duration;
    const double tau = (t - spec_.start) / spec_.duration;
    return spec_.angle / spec_.duration * (1 - std::cos(2 * kPi * tau));
  }
  if (t <= spec_.times.front() || t >= spec_.times.back()) return 0.0;
  const int i = segment(t);
  const std::vector<double>& c = c_[i];
  const double h = t - spec_.times[i];
  return c[1] + h * (2 * c[2] + h * (3 * c[3] + h * (4 * c[4] + h * 5 * c[5])));
}

double SlewProfile::acceleration(double t) const {
  if (!spec_.table) {
    if (t <= spec_.start || t >= spec_.start + spec_.duration) return 0.0;
    if (spec_.linear) return 0.0;  // the start and stop impulses of a constant rate are not modelled
    const double tau = (t - spec_.start) / spec_.duration;
    return spec_.angle / (spec_.duration * spec_.duration) * 2 * kPi * std::sin(2 * kPi * tau);
  }
  if (t <= spec_.times.front() || t >= spec_.times.back()) return 0.0;
  const int i = segment(t);
  const std::vector<double>& c = c_[i];
  const double h = t - spec_.times[i];
  return 2 * c[2] + h * (6 * c[3] + h * (12 * c[4] + h * 20 * c[5]));
}

}  // namespace orbiflex
