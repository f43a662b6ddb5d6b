// Kinematics of the tree for the equations of motion: every body frame's
// position, orientation, partial velocities and velocity-dependent
// accelerations, the deformation coordinates zeta = (eta, thermal amplitudes,
// deployment fields) with their rates, and the deformation-dependent shape
// integrals S, N, P of every body.
#pragma once
#include <Eigen/Dense>

#include "dynamics.hpp"

namespace orbiflex {

// The shape integrals in force: a deploying body's change with its length.
template <class S> const ShapeIntegrals& integralsOf(const BodyModel& bm, const BodyStateT<S>& b) {
  return bm.deploying() ? b.integrals : bm.integrals();
}

// Fills Data::body for (q, q_d); Data::orbit, sun, E, Edot, slewAngle, qdExt
// and the deploying bodies' lengths must be set for the present time.
template <class S>
void frameKinematics(const Model& model, DataT<S>& d, const Eigen::Ref<const VectorX<S>>& q,
                     const Eigen::Ref<const VectorX<S>>& qd);

// The inertia ∫ (r.r E - r r^T) dm of second moments R = ∫ r r^T dm (Eq. 2.36), its diagonal summed
// as R_bb + R_cc: tr(R) - R_aa would cancel the large R_aa of a long, slender tree.
template <class S> Mat3<S> inertiaOf(const Mat3<S>& R) {
  Mat3<S> inertia;
  inertia << R(1, 1) + R(2, 2), -R(0, 1), -R(0, 2),  //
      -R(1, 0), R(0, 0) + R(2, 2), -R(1, 2),         //
      -R(2, 0), -R(2, 1), R(0, 0) + R(1, 1);
  return inertia;
}

}  // namespace orbiflex
