#include "environment.hpp"

#include "constants.hpp"

#include <cmath>

#include "dual.hpp"

namespace orbiflex {

namespace {

// Vallado Table 8-4: base altitude h0 [km], nominal density rho0 [kg/m^3], scale height H [km].
struct AtmosphereBand {
  double h0, rho0, H;
};
constexpr AtmosphereBand kAtmosphere[] = {
    {0, 1.225, 7.249},          {25, 3.899e-2, 6.349},     {30, 1.774e-2, 6.682},     {40, 3.972e-3, 7.554},
    {50, 1.057e-3, 8.382},      {60, 3.206e-4, 7.714},     {70, 8.770e-5, 6.549},     {80, 1.905e-5, 5.799},
    {90, 3.396e-6, 5.382},      {100, 5.297e-7, 5.877},    {110, 9.661e-8, 7.263},    {120, 2.438e-8, 9.473},
    {130, 8.484e-9, 12.636},    {140, 3.845e-9, 16.149},   {150, 2.070e-9, 22.523},   {180, 5.464e-10, 29.740},
    {200, 2.789e-10, 37.105},   {250, 7.248e-11, 45.546},  {300, 2.418e-11, 53.628},  {350, 9.518e-12, 53.298},
    {400, 3.725e-12, 58.515},   {450, 1.585e-12, 60.828},  {500, 6.967e-13, 63.822},  {600, 1.454e-13, 71.835},
    {700, 3.614e-14, 88.667},   {800, 1.170e-14, 124.64},  {900, 5.245e-15, 181.05},  {1000, 3.019e-15, 268.00},
};

template <class S> S absolute(const S& x) { return x < S(0.0) ? S(-x) : x; }

// Solar pressure on a flat element (area A, normal n toward the sun, cos t = n . s > 0).
template <class S> Vec3<S> flatSolar(const SurfaceSpec& f, double pressureArea, const Vec3<S>& s, const Vec3<S>& n,
                                     const S& cosine) {
  return -pressureArea * cosine * ((1.0 - f.specular) * s + 2.0 * (f.specular * cosine + f.diffuse / 3.0) * n);
}

}  // namespace

double exponentialDensity(double altitude) {
  const double h = altitude / 1000.0;
  int band = 0;
  for (int i = 0; i < static_cast<int>(std::size(kAtmosphere)); ++i)
    if (h >= kAtmosphere[i].h0) band = i;
  const AtmosphereBand& b = kAtmosphere[band];
  return b.rho0 * std::exp(-(h - b.h0) / b.H);
}

EnvironmentState environmentAt(const Spacecraft& sc, const OrbitState& orbit, const Eigen::Vector3d& sunOrbit) {
  const EnvironmentSpec& spec = sc.environment;
  EnvironmentState env;
  const double e = sc.orbit.eccentricity, P = sc.orbit.period;
  const double a = std::cbrt(kEarthMu * P * P / (4 * kPi * kPi));
  const double p = a * (1 - e * e), r = p / (1 + e * std::cos(orbit.theta));
  env.altitude = r - kEarthRadius;
  const double sy = sunOrbit(1);  // the sun along the local vertical
  env.eclipse = spec.shadow && sy < 0 && r * r * (1 - sy * sy) < kEarthRadius * kEarthRadius;
  env.pressure = spec.solarPressure && !env.eclipse ? spec.solarPressureAt1AU : 0.0;
  if (spec.drag) {
    env.density = spec.density >= 0 ? spec.density : exponentialDensity(env.altitude);
    const double h = r * r * orbit.thetaDot;  // specific angular momentum (0 in a frozen orbit)
    env.wind = Eigen::Vector3d(0, e * std::sin(orbit.theta) * h / p, r * orbit.thetaDot);
    if (spec.coRotation) env.wind(2) -= kEarthRotation * r;  // omega_E X_s x r Y_s = omega_E r Z_s
  }
  return env;
}

template <class S>
void surfaceLoads(const BodySpec& spec, const BodyModel& bm, const ShapeIntegrals& integrals, double extent,
                  const Vec3<S>& bodyS, const Vec3<S>& sun, const Vec3<S>& wind, const EnvironmentState& env,
                  Eigen::Matrix<S, Eigen::Dynamic, 1>& force, SurfaceLoad<S>& solar, SurfaceLoad<S>& drag) {
  const SurfaceSpec& f = spec.surface;
  solar = SurfaceLoad<S>{};
  drag = SurfaceLoad<S>{};
  const double q = 0.5 * env.density * f.dragCoefficient;
  if (spec.kind == BodyKind::Rigid) {
    for (const SurfaceSpec::Facet& facet : f.facets) {
      const Vec3<S> n = facet.normal.cast<S>();
      const S cosine = n.dot(sun), windward = n.dot(wind);
      Vec3<S> F = Vec3<S>::Zero();
      if (env.pressure > 0 && cosine > S(0.0)) {
        F = flatSolar(f, env.pressure * facet.area, sun, n, cosine);
        solar.force += F;
        solar.torque += facet.position.cast<S>().cross(F);
      }
      if (q > 0 && windward > S(0.0)) {
        F = -(q * facet.area) * windward * wind;
        drag.force += F;
        drag.torque += facet.position.cast<S>().cross(F);
      }
    }
  } else {
    // the uniform load per unit area (plate) or length (beam), body frame
    Vec3<S> solarLoad = Vec3<S>::Zero(), dragLoad = Vec3<S>::Zero();
    if (spec.kind == BodyKind::Plate) {
      const Vec3<S> z = Vec3<S>::UnitZ();
      const S c = sun(2);
      if (env.pressure > 0 && c != S(0.0)) solarLoad = flatSolar(f, env.pressure, sun, c > S(0.0) ? z : Vec3<S>(-z), absolute(c));
      if (q > 0) dragLoad = -q * absolute(wind(2)) * wind;
    } else {
      const Vec3<S> sn(S(0.0), sun(1), sun(2));  // s - (s . X) X
      const S sn2 = sn.squaredNorm();
      if (env.pressure > 0 && sn2 > S(0.0)) {
        using std::sqrt;
        const S sinG = sqrt(sn2);
        solarLoad = -(env.pressure * f.diameter) *
                    ((f.absorbed + f.diffuse) * sinG * sun + (4.0 / 3.0 * f.specular) * sinG * sn + (kPi / 6.0 * f.diffuse) * sn);
      }
      const S across2 = wind(1) * wind(1) + wind(2) * wind(2);  // |w x X|^2
      if (q > 0 && across2 > S(0.0)) {
        using std::sqrt;
        dragLoad = -(q * f.diameter) * sqrt(across2) * wind;
      }
    }
    // area (length) per unit mass k: the load per unit mass is k f
    const double k = (spec.kind == BodyKind::Plate ? bm.width() : 1.0) / bm.lineDensity();
    const Vec3<S> arm = k * bodyS;
    solar.force = extent * solarLoad;
    solar.torque = arm.cross(solarLoad);
    drag.force = extent * dragLoad;
    drag.torque = arm.cross(dragLoad);
    for (int r = 0; r < bm.shapeCount(); ++r)
      force(6 + r) += k * integrals.S1.col(r).dot((solarLoad + dragLoad).template cast<S>());
  }
  force.template head<3>() += solar.force + drag.force;
  force.template segment<3>(3) += solar.torque + drag.torque;
}

template void surfaceLoads(const BodySpec&, const BodyModel&, const ShapeIntegrals&, double, const Vec3<double>&,
                           const Vec3<double>&, const Vec3<double>&, const EnvironmentState&, Eigen::VectorXd&,
                           SurfaceLoad<double>&, SurfaceLoad<double>&);
template void surfaceLoads(const BodySpec&, const BodyModel&, const ShapeIntegrals&, double, const Vec3<Dual<double>>&,
                           const Vec3<Dual<double>>&, const Vec3<Dual<double>>&, const EnvironmentState&,
                           Eigen::Matrix<Dual<double>, Eigen::Dynamic, 1>&, SurfaceLoad<Dual<double>>&,
                           SurfaceLoad<Dual<double>>&);

}  // namespace orbiflex
