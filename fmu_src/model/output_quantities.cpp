#include "dynamics.hpp"
#include "body_forces.hpp"
#include "kinematics.hpp"

namespace orbiflex {

// What only the outputs need, from the last evaluation: the derivatives need none of it.
template <class S> void outputQuantities(const Model& model, DataT<S>& d) {
  using Vector3 = Vec3<S>;
  if (d.outputsValid) return;
  d.outputsValid = true;
  const int n = model.coordinateCount();
  const double M = model.totalMass();
  // Second moments about the centre of mass (those about O_c from the evaluation when it used them).
  if (!model.rootFromMoments()) {
    d.secondMoments.setZero();
    for (int k = 0; k < model.bodyCount(); ++k) {
      ownSums(model, k, d.body[k]);
      d.secondMoments += d.body[k].moments;
    }
  }
  d.Nsys = d.secondMoments - M * d.cm * d.cm.transpose();
  d.inertiaSys = inertiaOf(d.Nsys);

  // Momenta: every column's (DataT::momentum, and angularColumns about O_c) times its speed, in F_c;
  // the angular momentum then about the centre of mass, in F_s components.
  d.linearMomentum.noalias() = d.momentum * d.qdExt;
  d.potentialElastic = 0;
  for (int k = 0; k < model.bodyCount(); ++k) d.potentialElastic += d.body[k].elasticEnergy;
  if (model.rootFromMoments()) {  // and the root columns' moments: at the angular velocity w they give,
    // Σ ∫ r x (w x r) dm = (tr(R) E - R) w with R = Σ ∫ r r^T dm about O_c
    const Vector3 w = d.body[0].JL.template block<3, kRootColumns>(3, 0) *
                      Eigen::Matrix<S, kRootColumns, 1>(d.qdExt(0), d.qdExt(1), d.qdExt(2), d.qdExt(n));
    d.angularMomentum.noalias() = d.angularColumns * d.qdExt;
    d.angularMomentum += inertiaOf(d.secondMoments) * w;
  } else {  // no moments of momentum formed: each body's, o x (C p_V) + C p_Omega with p = Σ MJ q_dot
    d.angularMomentum.setZero();
    for (int k = 0; k < model.bodyCount(); ++k) {
      const BodyStateT<S>& b = d.body[k];
      const std::vector<int>& cols = model.activeColumns(k);
      const int na = static_cast<int>(cols.size()), ng = na - model.body(k).modeCount();
      Eigen::Matrix<S, 6, 1> p = Eigen::Matrix<S, 6, 1>::Zero();
      for (int c = 0; c < na; ++c) p += Eigen::Map<const Eigen::Matrix<S, 6, 1>>(projectedColumn(b, ng, c)) * d.qdExt(cols[c]);
      d.angularMomentum += b.o.cross(b.C * p.template head<3>()) + b.C * p.template tail<3>();
    }
  }
  d.angularMomentum = d.attitudeMatrix * (d.angularMomentum - d.cm.cross(d.linearMomentum));

  // Torque that enforces each slew: its row of the extended equations.
  for (int s = 0; s < d.slewTorque.size(); ++s)
    d.slewTorque(s) = d.massExt.row(n + 1 + s).dot(d.qddExt) - d.forceExt(n + 1 + s);

  // Energies: T = T2 + T1 + T0 over the velocities (q_d, slew rates) and theta_d, with the
  // generalized momenta dT/dq_dot = massExt qdExt; Jacobi integral T2 - T0 + U.
  d.scratchExt.noalias() = d.massExt * d.qdExt;
  d.kinetic = 0.5 * d.qdExt.dot(d.scratchExt);
  const double thetaDot = d.orbit.thetaDot;
  d.kinetic0 = 0.5 * thetaDot * thetaDot * d.massExt(n, n);
  const S kinetic1 = thetaDot * (d.massExt.row(n).dot(d.qdExt) - d.massExt(n, n) * thetaDot);
  d.kinetic2 = d.kinetic - kinetic1 - d.kinetic0;
  // Eq. (2.38) without the constant -mu M / R; with I = tr(N) E - N it reads
  // mu/(2 R^3) (tr N - 3 l^T N l), N the second moments about C^f.
  d.potentialGravity = 0.5 * d.orbit.muOverR3 * (d.Nsys.trace() - 3.0 * d.l.dot(d.Nsys * d.l));
  // Eq. (3.11) and its rate.
  const Vector3 rate = d.qdExt.template head<3>();
  d.omegaLib = d.E * rate;
  d.omegaLibDot = d.E * d.qdd.template head<3>() + d.Edot * rate;
}

template void outputQuantities(const Model&, Data&);
template void outputQuantities(const Model&, DataT<DualNumber>&);

}  // namespace orbiflex
