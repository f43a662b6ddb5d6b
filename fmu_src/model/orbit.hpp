// Keplerian orbit of the system centre of mass (thesis Eq. 2.41): true anomaly
// from Kepler's equation, its rates, and the gravity-gradient factor mu/R^3.
#pragma once

namespace orbiflex {

struct OrbitElements {
  double period = 0;             // s
  double eccentricity = 0;
  double trueAnomalyStart = 0;   // rad, at the experiment's start time
  double ascendingNode = 0;      // rad, rho: the sun lies at rho from the ascending node (Eq. 2.3, sun.hpp)
  double inclination = 0;        // rad, i
  double perigeeArgument = 0;    // rad, omega
  bool frozen = false;           // the fictitious theta_dot = 0 check of §3.6
};

struct OrbitState {
  double theta;      // true anomaly, rad, continuous (not wrapped)
  double thetaDot;   // rad/s
  double thetaDDot;  // rad/s^2
  double muOverR3;   // mu / R_cm^3, 1/s^2
};

class Orbit {
 public:
  explicit Orbit(const OrbitElements& elements);
  // t is the time since the experiment's start.
  OrbitState at(double t) const;
  double meanMotion() const { return n_; }

 private:
  OrbitElements el_;
  double n_;            // mean motion 2 pi / P
  double rootPlus_, rootMinus_, p3_, p15_;  // sqrt(1 + e), sqrt(1 - e), (1 - e^2)^3, (1 - e^2)^1.5
  double meanAnomaly0_; // mean anomaly at t = 0
};

}  // namespace orbiflex
