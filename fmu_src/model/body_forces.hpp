// Kane's method at the level of one body (DESIGN §4.3): its mass matrix over
// its local generalized velocities (V, Omega, zeta_dot) and its generalized
// forces (gravity gradient, strain, damping, velocity-dependent inertia).
#pragma once
#include <Eigen/Dense>

#include "dynamics.hpp"

namespace orbiflex {

// The body mass matrix's blocks that depend on the shape integrals alone (DataT's constructor;
// a deploying body's at every evaluation), and those that depend on the deformation.
template <class S> void massMatrixConstants(const ShapeIntegrals& I, BodyStateT<S>& b);
template <class S> void bodyMassMatrix(const BodyModel& bm, BodyStateT<S>& b);
// MJ = Mk JL and MJJ = JL^T Mk JL (Kane's projection on the body's active columns), but for the
// first `skipped` columns (neither MJ nor MJJ's rows and columns on them).
template <class S> void projectMassMatrix(const BodyModel& bm, BodyStateT<S>& b, int skipped);
template <class S>
Eigen::Matrix<S, 3, 1> bodyForce(const BodyModel& bm, BodyStateT<S>& b, const Eigen::Matrix<S, 3, 1>& l,
                                 const Eigen::Matrix<S, 3, 1>& cm, double muOverR3);

}  // namespace orbiflex
