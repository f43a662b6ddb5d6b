// The exact linearization of the plant by forward-mode automatic
// differentiation: the directional derivative of the state derivatives
// x_dot = (q_dot, q_dd) and of the outputs along a direction (dx, du) of the
// states and inputs at (t, x, u). The equations of motion (Eq. 2.43) run once
// on dual numbers (dynamics.hpp); the tangent of the mass-matrix solve,
// M d(q_dd) = dQ - db - dM q_dd, is a back-substitution with the double
// factorization of M (positive_solver.hpp). Sized once per Model; a direction
// allocates nothing.
#pragma once
#include <Eigen/Dense>

#include "dynamics.hpp"
#include "model.hpp"
#include "variables.hpp"

namespace orbiflex {

class TangentModel {
 public:
  explicit TangentModel(const Model& model);

  // Evaluates along (dx, du); false where evaluate() fails (the mass matrix
  // is not positive definite or a value is not finite).
  bool directional(const Model& model, double t, const Eigen::VectorXd& x, const Inputs& u,
                   const Eigen::VectorXd& dx, const Inputs& du);
  // d(x_dot) along the last direction: (d(configuration rate), d(q_dd)).
  const Eigen::VectorXd& stateDerivative() const { return dxDot_; }
  // d(output v) along the last direction.
  double output(const Model& model, const Variable& v);

 private:
  DataT<DualNumber> data_;
  VectorX<DualNumber> x_;
  InputsT<DualNumber> u_;
  Eigen::VectorXd dxDot_;
};

}  // namespace orbiflex
