// Direction of the sun in the orbital frame F_s (thesis §2.2.4, Eqs. 2.3-2.4
// with a_1's misprinted sin(phi) read as sin(rho), DESIGN §4).
//
// The geometry the printed equations describe: the sun lies in the ecliptic
// at the angle rho from the orbit's ascending node N, measured about the
// ecliptic's north pole Z_e (the pole the orbit normal leans to for i < 90
// deg), i.e. from N toward E = Z_e x N. The orbit plane is tilted about N by
// the inclination i; omega is the argument of the perigee and theta the true
// anomaly, so the spacecraft is at the argument of latitude u = omega + theta
// from N. The thesis's u_hat (Eq. 2.3) is the direction the radiation travels,
// from the sun to the spacecraft; this function returns the opposite, the unit
// vector s = -u_hat toward the sun. With M = W x N in the orbit plane, 90 deg
// ahead of N, and W the orbit normal (= X_s), E = cos i M - sin i W, so
//   s = cos rho N + sin rho cos i M - sin rho sin i W,
// and with Y_s = cos u N + sin u M (local vertical), Z_s = -sin u N + cos u M:
//   s . X_s = -sin rho sin i                               (= -a_3)
//   s . Y_s =  cos rho cos u + sin rho cos i sin u          (= a_1 cos theta - a_2 sin theta)
//   s . Z_s = -cos rho sin u + sin rho cos i cos u          (= -a_1 sin theta - a_2 cos theta)
#pragma once
#include <cmath>

#include "orbit.hpp"
#include "rotation.hpp"

namespace orbiflex {

template <class S> Vec3<S> sunInOrbitFrame(const OrbitElements& o, const S& theta) {
  using std::cos; using std::sin;
  const double cr = std::cos(o.ascendingNode), sr = std::sin(o.ascendingNode);
  const double ci = std::cos(o.inclination), si = std::sin(o.inclination);
  const S u = o.perigeeArgument + theta;  // argument of latitude
  const S cu = cos(u), su = sin(u);
  return Vec3<S>(S(-sr * si), cr * cu + sr * ci * su, -cr * su + sr * ci * cu);
}

}  // namespace orbiflex
