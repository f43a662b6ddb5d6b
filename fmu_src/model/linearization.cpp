#include "linearization.hpp"

namespace orbiflex {

TangentModel::TangentModel(const Model& model)
    : data_(model), x_(VectorX<DualNumber>::Zero(model.configurationCount() + model.coordinateCount())),
      dxDot_(Eigen::VectorXd::Zero(model.configurationCount() + model.coordinateCount())) {}

bool TangentModel::directional(const Model& model, double t, const Eigen::VectorXd& x, const Inputs& u,
                               const Eigen::VectorXd& dx, const Inputs& du) {
  const int n = model.coordinateCount(), nq = model.configurationCount();
  for (int i = 0; i < nq + n; ++i) x_(i) = DualNumber(x(i), dx(i));
  for (int i = 0; i < 3; ++i) {
    u_.generalizedTorque(i) = DualNumber(u.generalizedTorque(i), du.generalizedTorque(i));
    u_.bodyTorque(i) = DualNumber(u.bodyTorque(i), du.bodyTorque(i));
  }
  if (!evaluate(model, data_, t, x_.head(nq), x_.tail(n), u_)) return false;
  for (int i = 0; i < nq; ++i) dxDot_(i) = data_.configurationRate(i).d;
  for (int i = 0; i < n; ++i) dxDot_(nq + i) = data_.qdd(i).d;
  return true;
}

double TangentModel::output(const Model& model, const Variable& v) {
  if (v.output == OutputKind::FltMass || v.output == OutputKind::FltForce) reducedDynamics(model, data_);
  outputQuantities(model, data_);
  return outputValue(model, data_, v).d;
}

}  // namespace orbiflex
