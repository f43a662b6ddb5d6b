#include "orbit.hpp"

#include <cmath>

namespace orbiflex {

namespace {
constexpr double kTwoPi = 6.283185307179586476925286766559;

// tan(theta / 2) = sqrt((1 + e) / (1 - e)) tan(E / 2), with the factors sqrt(1 + e) and sqrt(1 - e).
double eccentricToTrue(double E, double rootPlus, double rootMinus) {
  return 2.0 * std::atan2(rootPlus * std::sin(0.5 * E), rootMinus * std::cos(0.5 * E));
}
}  // namespace

Orbit::Orbit(const OrbitElements& elements)
    : el_(elements), n_(kTwoPi / elements.period), rootPlus_(std::sqrt(1.0 + elements.eccentricity)),
      rootMinus_(std::sqrt(1.0 - elements.eccentricity)),
      p3_(std::pow(1.0 - elements.eccentricity * elements.eccentricity, 3)),
      p15_(std::pow(1.0 - elements.eccentricity * elements.eccentricity, 1.5)) {
  const double e = el_.eccentricity;
  const double th = el_.trueAnomalyStart;
  // tan(E / 2) = sqrt((1 - e) / (1 + e)) tan(theta / 2), the inverse of eccentricToTrue
  const double E = 2.0 * std::atan2(rootMinus_ * std::sin(0.5 * th), rootPlus_ * std::cos(0.5 * th));
  // Keep the revolution count of the start anomaly so theta stays continuous.
  const double turns = std::round((th - eccentricToTrue(E, rootPlus_, rootMinus_)) / kTwoPi);
  meanAnomaly0_ = E - e * std::sin(E) + kTwoPi * turns;
}

OrbitState Orbit::at(double t) const {
  const double e = el_.eccentricity;
  double theta = el_.trueAnomalyStart;
  if (!el_.frozen) {
    const double M = meanAnomaly0_ + n_ * t;
    const double turns = std::round(M / kTwoPi);
    const double Mr = M - kTwoPi * turns;
    // Kepler's equation E - e sin E = M by Newton (e < 1), from E = M + e sin M.
    double E = Mr + e * std::sin(Mr);
    for (int it = 0; it < 50; ++it) {
      const double dE = (E - e * std::sin(E) - Mr) / (1.0 - e * std::cos(E));
      E -= dE;
      if (std::abs(dE) < 1e-15) break;
    }
    theta = eccentricToTrue(E, rootPlus_, rootMinus_) + kTwoPi * turns;
  }
  const double k = 1.0 + e * std::cos(theta);
  OrbitState s;
  s.theta = theta;
  s.muOverR3 = n_ * n_ * k * k * k / p3_;  // Eq. (2.41) with h^2 = mu a (1 - e^2)
  if (el_.frozen) {
    s.thetaDot = 0.0;
    s.thetaDDot = 0.0;
  } else {
    s.thetaDot = n_ * k * k / p15_;  // R^2 theta_dot = h
    s.thetaDDot = -2.0 * e * std::sin(theta) * s.thetaDot * s.thetaDot / k;
  }
  return s;
}

}  // namespace orbiflex
