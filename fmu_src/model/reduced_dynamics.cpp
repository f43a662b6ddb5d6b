#include "dynamics.hpp"
#include "rotation.hpp"

namespace orbiflex {

// Eq. (5.8a): with M q_dd + F = Q partitioned into librational (r) and
// flexible (f) rows and Q_f = 0,  M~ = M_rr - M_rf M_ff^-1 M_fr  and
// F~ = F_r - M_rf M_ff^-1 F_f, where F = -(rhs less the control torques).
template <class S> void reducedDynamics(const Model& model, DataT<S>& d) {
  if (d.reducedValid) return;
  d.reducedValid = true;
  const int n = model.coordinateCount();
  const auto massQ = d.massExt.topLeftCorner(n, n);
  const Vec3<S> control = d.inputs.generalizedTorque + d.E.transpose() * d.inputs.bodyTorque;
  d.fltMass = massQ.template topLeftCorner<3, 3>();
  d.fltForce = control - d.rhs.template head<3>();
  if (n == 3) return;
  d.solverFlexible.compute(massQ.bottomRightCorner(n - 3, n - 3));
  d.flexibleRhs.template leftCols<3>() = massQ.bottomLeftCorner(n - 3, 3);
  d.flexibleRhs.col(3) = -d.rhs.tail(n - 3);
  d.solverFlexible.solveInPlace(d.flexibleRhs);
  d.fltMass.noalias() -= massQ.topRightCorner(3, n - 3) * d.flexibleRhs.template leftCols<3>();
  d.fltForce.noalias() -= massQ.topRightCorner(3, n - 3) * d.flexibleRhs.col(3);
}

template void reducedDynamics(const Model&, Data&);
template void reducedDynamics(const Model&, DataT<DualNumber>&);

}  // namespace orbiflex
