#include "dynamics.hpp"

#include <cmath>

#include "body_forces.hpp"
#include "kinematics.hpp"
#include "rotation.hpp"
#include "sun.hpp"

namespace orbiflex {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Data::Data(const Model& model) {
  const int n = model.coordinateCount(), nc = n + model.prescribedCount();
  body.resize(model.bodyCount());
  for (int k = 0; k < model.bodyCount(); ++k) {
    const BodyModel& bm = model.body(k);
    const int nk = bm.modeCount(), nz = bm.shapeCount();
    BodyState& b = body[k];
    b.JV = Eigen::MatrixXd::Zero(3, nc);
    b.JW = Eigen::MatrixXd::Zero(3, nc);
    b.P.assign(nz, Matrix3d::Zero());
    b.zeta = b.zetaDot = b.zetaAcc0 = Eigen::VectorXd::Zero(nz);
    b.JL = Eigen::MatrixXd::Zero(6 + nz, nc);
    b.JL.block(6, model.offset(k), nk, nk).setIdentity();  // eta_dot_k is its own partial velocity
    if (bm.deploying()) {
      b.integrals = bm.integrals();
      b.JL(6 + bm.deployFirstColumn(), model.deployColumn(k)) = 1.0;  // the e_x field moves at l_dot
    }
    b.Mk = Eigen::MatrixXd::Zero(6 + nz, 6 + nz);
    const int na = static_cast<int>(model.activeColumns(k).size());
    b.JLa = Eigen::MatrixXd::Zero(6 + nz, na);
    b.MJ = Eigen::MatrixXd::Zero(6 + nz, na);
    b.MJJ = Eigen::MatrixXd::Zero(na, na);
    b.JF = Eigen::VectorXd::Zero(na);
    b.force = Eigen::VectorXd::Zero(6 + nz);
  }
  massExt = Eigen::MatrixXd::Zero(nc, nc);
  momentum = Eigen::MatrixXd::Zero(3, nc);
  forceExt = qdExt = qddExt = scratchExt = Eigen::VectorXd::Zero(nc);
  prescribedAcc = Eigen::VectorXd::Zero(model.prescribedCount());
  rhs = qdd = scratchQ = Eigen::VectorXd::Zero(n);
  massQ = Eigen::MatrixXd::Zero(n, n);
  ldlt = Eigen::LDLT<Eigen::MatrixXd>(n);
  ldltFlexible = Eigen::LDLT<Eigen::MatrixXd>(n - 3);
  flexibleRhs = Eigen::MatrixXd::Zero(n - 3, 4);
  slewAngle = slewTorque = Eigen::VectorXd::Zero(model.slewBodies().size());
}

namespace {

// Eq. (4.6)'s last term as the thesis adds it: (m'/m) dT/dq_dot, with m the
// deployed mass of the deploying appendages. It is not a consequence of the
// material's motion (the default model conserves angular momentum without it);
// configurations ask for it with deployment_model: thesis.
double thesisMassRate(const Model& model, const Data& d) {
  double mass = 0, rate = 0;
  for (int k : model.deployBodies()) {
    mass += model.body(k).lineDensity() * d.body[k].length;
    rate += model.body(k).lineDensity() * d.body[k].lengthRate;
  }
  return mass > 0 ? rate / mass : 0.0;
}

// The thesis_appendage scope: m'/m of body k (its deployed mass rho l, so l_dot / l), 0 otherwise.
double thesisAppendageRate(const Model& model, int k, const BodyState& b) {
  const Spacecraft& sc = model.spacecraft();
  if (!sc.thesisMassRate || sc.massRateScope != Spacecraft::MassRateScope::Appendage) return 0.0;
  return model.body(k).deploying() ? b.lengthRate / b.length : 0.0;
}

}  // namespace

bool evaluate(const Model& model, Data& d, double t, const Eigen::Ref<const Eigen::VectorXd>& q,
              const Eigen::Ref<const Eigen::VectorXd>& qd, const Inputs& inputs) {
  const int n = model.coordinateCount(), np = model.prescribedCount();
  d.t = t;
  d.attitude = q.head<3>();
  d.orbit = model.orbit().at(t);
  // Prescribed motion: theta and the slew angles with their rates and accelerations.
  d.qdExt.head(n) = qd;
  d.qdExt(n) = d.orbit.thetaDot;
  d.prescribedAcc(0) = d.orbit.thetaDDot;
  for (std::size_t s = 0; s < model.slewBodies().size(); ++s) {
    const SlewProfile& slew = model.slew(model.slewBodies()[s]);
    d.slewAngle(s) = slew.angle(t);
    d.qdExt(n + 1 + s) = slew.rate(t);
    d.prescribedAcc(1 + s) = slew.acceleration(t);
  }
  for (int k : model.deployBodies()) {
    const BodyModel& bm = model.body(k);
    BodyState& b = d.body[k];
    const int col = model.deployColumn(k);
    b.length = bm.deployStartLength() + bm.deployProfile().angle(t);
    b.lengthRate = d.qdExt(col) = bm.deployProfile().rate(t);
    d.prescribedAcc(col - n) = bm.deployProfile().acceleration(t);
    bm.integralsAt(b.length, b.integrals);
  }
  d.sun = attitudeMatrix(q(0), q(1), q(2)).transpose() * sunInOrbitFrame(model.spacecraft().orbit, d.orbit.theta);
  frameKinematics(model, d, q, qd);

  // Instantaneous centre of mass (Eq. 2.11) and the second moments about it.
  const double M = model.totalMass();
  d.cm.setZero();
  for (int k = 0; k < model.bodyCount(); ++k)
    d.cm += model.body(k).mass() * d.body[k].o + d.body[k].C * d.body[k].S;
  d.cm /= M;
  d.Nsys = -M * d.cm * d.cm.transpose();
  for (int k = 0; k < model.bodyCount(); ++k) {
    const BodyState& b = d.body[k];
    const Vector3d CS = b.C * b.S;
    d.Nsys += model.body(k).mass() * b.o * b.o.transpose() + b.o * CS.transpose() + CS * b.o.transpose() +
              b.C * b.N * b.C.transpose();
  }
  d.inertiaSys = d.Nsys.trace() * Matrix3d::Identity() - d.Nsys;  // Eq. (2.36)
  d.l = localVertical(q(0), q(1), q(2));

  d.massExt.setZero();
  d.momentum.setZero();
  d.linearMomentum.setZero();
  d.angularMomentum.setZero();
  d.forceExt.setZero();
  d.cmAccel0.setZero();
  d.potentialElastic = 0;
  for (int k = 0; k < model.bodyCount(); ++k) {
    const BodyModel& bm = model.body(k);
    BodyState& b = d.body[k];
    bodyMassMatrix(bm, b);
    // Kane projection on the columns the body's motion depends on.
    const std::vector<int>& cols = model.activeColumns(k);
    const int na = static_cast<int>(cols.size());
    for (int c = 0; c < na; ++c) b.JLa.col(c) = b.JL.col(cols[c]);
    b.MJ.noalias() = b.Mk * b.JLa;
    // Momenta of the body (local): linear, and angular about its origin.
    Eigen::Matrix<double, 6, 1> p = Eigen::Matrix<double, 6, 1>::Zero();
    for (int c = 0; c < na; ++c) p += b.MJ.col(c).head<6>() * d.qdExt(cols[c]);
    const Vector3d linear = b.C * p.head<3>();
    d.linearMomentum += linear;
    d.angularMomentum += b.o.cross(linear) + b.C * p.tail<3>();
    b.MJJ.noalias() = b.JLa.transpose() * b.MJ;
    d.cmAccel0 += bodyForce(bm, b, d.l, d.cm, d.orbit.muOverR3);
    b.JF.noalias() = b.JLa.transpose() * b.force;
    // deployment_model: thesis_appendage: Eq. (4.6)'s (m'/m) dT/dq_dot per deploying body, with the body's
    // own generalized momenta (J^T M_k J q_dot) and m its deployed mass, so m'/m = l_dot / l.
    const double ownMassRate = thesisAppendageRate(model, k, b);
    for (int c = 0; c < na; ++c) {
      for (int r = 0; r < na; ++r) d.massExt(cols[r], cols[c]) += b.MJJ(r, c);
      d.momentum.col(cols[c]).noalias() += b.C * b.MJ.col(c).head<3>();
      d.forceExt(cols[c]) += b.JF(c);
      if (ownMassRate != 0.0 && cols[c] < n)
        for (int r = 0; r < na; ++r) d.forceExt(cols[c]) -= ownMassRate * b.MJJ(c, r) * d.qdExt(cols[r]);
    }
    d.potentialElastic += b.elasticEnergy;
  }
  // Angular momentum about the centre of mass, in F_s components.
  d.angularMomentum = attitudeMatrix(q(0), q(1), q(2)) * (d.angularMomentum - d.cm.cross(d.linearMomentum));
  // Kinetic energy relative to the moving centre of mass: subtract the motion
  // of C^f (DESIGN §4.2), i.e. a point mass -M at the centre of mass.
  d.massExt.noalias() -= (1.0 / M) * d.momentum.transpose() * d.momentum;
  d.forceExt.noalias() += (1.0 / M) * d.momentum.transpose() * d.cmAccel0;

  // Applied forces: control torques.
  d.rhs = d.forceExt.head(n);
  d.rhs.noalias() -= d.massExt.topRightCorner(n, np) * d.prescribedAcc;
  const Matrix3d E = eulerRateMatrix(q(1), q(2));
  d.rhs.head<3>() += inputs.generalizedTorque + E.transpose() * inputs.bodyTorque;

  d.scratchExt.noalias() = d.massExt * d.qdExt;  // generalized momenta dT/dq_dot (and of the prescribed motion)
  if (model.spacecraft().thesisMassRate) {
    switch (model.spacecraft().massRateScope) {
      case Spacecraft::MassRateScope::System:
        d.rhs.noalias() -= thesisMassRate(model, d) * d.scratchExt.head(n);
        break;
      case Spacecraft::MassRateScope::Flexible:  // each deploying body's own modal rows, m'/m = l_dot / l
        for (int k : model.deployBodies()) {
          const int nk = model.body(k).modeCount();
          d.rhs.segment(model.offset(k), nk) -=
              (d.body[k].lengthRate / d.body[k].length) * d.scratchExt.segment(model.offset(k), nk);
        }
        break;
      case Spacecraft::MassRateScope::Appendage:  // added body by body above
        break;
    }
  }

  d.massQ = d.massExt.topLeftCorner(n, n);
  d.ldlt.compute(d.massQ);
  if (d.ldlt.info() != Eigen::Success || !d.ldlt.isPositive() || (d.ldlt.vectorD().array() <= 0).any()) return false;
  d.qdd = d.ldlt.solve(d.rhs);
  d.qddExt.head(n) = d.qdd;
  d.qddExt.tail(np) = d.prescribedAcc;
  // Torque that enforces each slew: its row of the extended equations.
  for (int s = 0; s < d.slewTorque.size(); ++s)
    d.slewTorque(s) = d.massExt.row(n + 1 + s).dot(d.qddExt) - d.forceExt(n + 1 + s);

  d.inputs = inputs;
  d.reducedValid = false;

  // Energies: T = T2 + T1 + T0 over the velocities (q_d, slew rates) and theta_d;
  // Jacobi integral T2 - T0 + U.
  d.kinetic = 0.5 * d.qdExt.dot(d.scratchExt);
  const double thetaDot = d.orbit.thetaDot;
  d.kinetic0 = 0.5 * thetaDot * thetaDot * d.massExt(n, n);
  const double kinetic1 = thetaDot * (d.massExt.row(n).dot(d.qdExt) - d.massExt(n, n) * thetaDot);
  d.kinetic2 = d.kinetic - kinetic1 - d.kinetic0;
  // Eq. (2.38) without the constant -mu M / R; with I = tr(N) E - N it reads
  // mu/(2 R^3) (tr N - 3 l^T N l), N the second moments about C^f.
  d.potentialGravity = 0.5 * d.orbit.muOverR3 * (d.Nsys.trace() - 3.0 * d.l.dot(d.Nsys * d.l));
  // Eq. (3.11) and its rate.
  d.omegaLib = E * qd.head<3>();
  d.omegaLibDot = E * d.qdd.head<3>() + eulerRateMatrixDot(q(1), q(2), qd(1), qd(2)) * qd.head<3>();
  return d.qdd.allFinite() && std::isfinite(d.kinetic);
}

}  // namespace orbiflex
