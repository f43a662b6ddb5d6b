// The environment beyond gravity gradient (issue 12): solar radiation
// pressure with the Earth's cylindrical shadow, and aerodynamic drag in an
// exponential atmosphere, as loads on the surfaces the bodies declare.
//
// Solar pressure on a flat element of area A, unit normal n facing the sun
// s (cos t = n . s > 0), with absorbed, specular and diffuse fractions
// (c_a + c_s + c_d = 1) (Wertz, Spacecraft Attitude Determination, §17.2):
//   F = -P A cos t [ (1 - c_s) s + 2 (c_s cos t + c_d / 3) n ].
// On a cylinder of diameter D and axis a, integrated over its lit half,
// per unit length, with s_n = s - (s . a) a and sin g = |s_n|:
//   f = -P D [ (c_a + c_d) sin g s + (4/3) c_s sin g s_n + (pi/6) c_d s_n ].
// Drag on a flat element moving at w relative to the air (n . w > 0), and on
// a cylinder per unit length:
//   F = -1/2 rho C_D A (n . w) w,     f = -1/2 rho C_D D |w x a| w.
// A plate takes both faces (n = +-Z, the lit or windward one), a beam its
// cylinder along X, a rigid body its one-sided facets. On a uniform plate or
// beam the load per unit area (length) f is the same at every point in the
// body frame (the undeformed normal), so its generalized forces follow from
// the shape integrals: with k the area (length) per unit mass,
//   Q_V = A f,  Q_Omega = k S x f,  Q_zeta_r = k S1_r . f      (S = ∫ u dm),
// the virtual work of the distributed load with no loop over the points.
#pragma once
#include <Eigen/Dense>

#include "body.hpp"
#include "orbit.hpp"
#include "rotation.hpp"
#include "spacecraft.hpp"

namespace orbiflex {

constexpr double kEarthMu = 3.986004418e14;      // m^3/s^2
constexpr double kEarthRadius = 6378.137e3;      // m, equatorial
constexpr double kEarthRotation = 7.2921159e-5;  // rad/s

// What the environment is at one instant: it depends on the time alone.
struct EnvironmentState {
  bool eclipse = false;
  double altitude = 0;   // m above the equatorial radius
  double density = 0;    // kg/m^3 (0: drag off)
  double pressure = 0;   // N/m^2 (0: solar pressure off, or in the shadow)
  Eigen::Vector3d wind = Eigen::Vector3d::Zero();  // velocity relative to the atmosphere, F_s, m/s
};

// Density of the exponential atmosphere (Vallado, Fundamentals of
// Astrodynamics, Table 8-4, from the U.S. Standard Atmosphere 1976 and
// CIRA-72): rho0 exp(-(h - h0) / H) in the band of h; 0 to 1000 km and above.
double exponentialDensity(double altitude);

// The orbit's radius from the period (a^3 = mu P^2 / 4 pi^2) and the true
// anomaly, the cylindrical shadow (the sun behind the Earth, s . Y_s < 0, and
// the spacecraft within R_E of the shadow's axis), the velocity of the
// Kepler orbit (r_dot Y_s + r theta_dot Z_s) less the co-rotating air.
EnvironmentState environmentAt(const Spacecraft& sc, const OrbitState& orbit, const Eigen::Vector3d& sunOrbit);

// Body-frame force and torque about the body's origin of one load.
template <class S> struct SurfaceLoad {
  Vec3<S> force = Vec3<S>::Zero(), torque = Vec3<S>::Zero();
};

// Adds the solar-pressure and drag loads on body k to its generalized force
// (local rows V, Omega, zeta of b.force); sun and wind are local (the wind
// is the body's velocity relative to the air); integrals are the current
// ones, extent the area (plate) or length (beam) exposed now.
template <class S>
void surfaceLoads(const BodySpec& spec, const BodyModel& bm, const ShapeIntegrals& integrals, double extent,
                  const Vec3<S>& bodyS, const Vec3<S>& sun, const Vec3<S>& wind, const EnvironmentState& env,
                  Eigen::Matrix<S, Eigen::Dynamic, 1>& force, SurfaceLoad<S>& solar, SurfaceLoad<S>& drag);

}  // namespace orbiflex
