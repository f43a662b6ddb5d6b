// Kane's method at the level of one body (DESIGN §4.3): its mass matrix over
// its local generalized velocities (V, Omega, zeta_dot) and its generalized
// forces (gravity gradient, strain, damping, velocity-dependent inertia).
#pragma once
#include <Eigen/Dense>

#include "dynamics.hpp"

namespace orbiflex {

// The body mass matrix's blocks that depend on the shape integrals alone (DataT's constructor;
// a deploying body's at every evaluation, frameKinematics, which also writes those that depend
// on the deformation).
template <class S> void massMatrixConstants(const ShapeIntegrals& I, BodyStateT<S>& b);
// MJ = Mk JL and MJJ = JL^T Mk JL (Kane's projection on the body's active columns), but for the
// first `skipped` columns (neither MJ nor MJJ's rows and columns on them) and what Mk holds.
template <class S> void projectMassMatrix(const BodyModel& bm, BodyStateT<S>& b, int skipped);
// Of the projection on the body's active columns, ng of them general (the others modal): column c of
// Mk JL, MJ's or on a modal column Mk's; entry (r, c), r <= c, of JL^T Mk JL, MJJ's or between two
// modal columns the modal mass in Mk.
template <class S> const S* projectedColumn(const BodyStateT<S>& b, int ng, int c) {
  return c < ng ? &b.MJ(0, c) : &b.Mk(0, c - ng);
}
template <class S> const S& projectedMass(const BodyStateT<S>& b, int ng, int r, int c) {
  return r < ng ? b.MJJ(r, c) : b.Mk(6 + r - ng, c - ng);
}
template <class S>
Eigen::Matrix<S, 3, 1> bodyForce(const BodyModel& bm, BodyStateT<S>& b, const Eigen::Matrix<S, 3, 1>& l,
                                 const Eigen::Matrix<S, 3, 1>& cm, double muOverR3);

}  // namespace orbiflex
