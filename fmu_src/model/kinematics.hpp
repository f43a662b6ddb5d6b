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

}  // namespace orbiflex
