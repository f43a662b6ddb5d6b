#include "dynamics.hpp"

#include <algorithm>
#include <cmath>

#include "body_forces.hpp"
#include "environment.hpp"
#include "kinematics.hpp"
#include "rotation.hpp"
#include "sun.hpp"

namespace orbiflex {

namespace {
// The first columns of Model::activeColumns(k), its parent's (B_c: the root columns).
int inheritedCount(const Model& model, int k) {
  return k == 0 ? kRootColumns : static_cast<int>(model.activeColumns(model.joint(k).parent).size());
}
}  // namespace

template <class S> DataT<S>::DataT(const Model& model)
    : solver(model), solverFlexible(model.coordinateCount() - 3, 4) {
  const int n = model.coordinateCount(), nc = n + model.prescribedCount();
  auto upper = [nc](int r, int c) { return std::min(r, c) + nc * std::max(r, c); };  // (r, c) in massExt's upper triangle
  body.resize(model.bodyCount());
  for (int k = 0; k < model.bodyCount(); ++k) {
    const BodyModel& bm = model.body(k);
    const int nk = bm.modeCount(), nz = bm.shapeCount();
    BodyStateT<S>& b = body[k];
    const int na = static_cast<int>(model.activeColumns(k).size());
    const int np = k == 0 ? 0 : model.body(model.joint(k).parent).shapeCount();
    b.jointRotation = Eigen::Matrix<S, 3, Eigen::Dynamic>::Zero(3, np);
    b.P.assign(nz, Mat3<S>::Zero());
    b.zeta = b.zetaDot = b.zetaAcc0 = VectorX<S>::Zero(nz);
    b.JL = MatrixX<S>::Zero(6 + nz, na);
    if (nk > 0) b.JL.block(6, model.activePosition(k, model.offset(k)), nk, nk).setIdentity();  // eta_dot_k: its own
    if (bm.deploying()) {
      b.integrals = bm.integrals();
      b.JL(6 + bm.deployFirstColumn(), model.activePosition(k, model.deployColumn(k))) = 1.0;  // e_x moves at l_dot
    }
    if (model.slewColumn(k) >= 0)  // the body turns about its own axis at the slew rate
      b.JL(3 + model.spacecraft().bodies[k].slew.axis, model.activePosition(k, model.slewColumn(k))) = 1.0;
    if (nz == 0) {  // a rigid body's shape integrals are constant (frameKinematics forms the others')
      b.S = bm.integrals().S0.cast<S>();
      b.N = bm.integrals().N0.cast<S>();
    }
    b.Mk = MatrixX<S>::Zero(6 + nz, nz);
    massMatrixConstants(bm.integrals(), b);
    b.MJ = MatrixX<S>::Zero(6 + nz, na);
    b.MJJ = MatrixX<S>::Zero(na, na);
    const std::vector<int>& cols = model.activeColumns(k);
    for (int c = 0; c < na; ++c)
      for (int r = 0; r <= c; ++r)
        b.massIndex.push_back(upper(cols[r], cols[c]));
    b.JF = VectorX<S>::Zero(na);
    b.force = VectorX<S>::Zero(6 + nz);
    b.inheritedColumns = inheritedCount(model, k);
    if (k != 0) {
      const int p = model.joint(k).parent;
      b.parentTwists = MatrixX<S>::Zero(6, model.activeColumns(p).size() - inheritedCount(model, p));
    }
  }
  // Every body's own columns and mass go to it and to each of its ancestors.
  for (int k = 0; k < model.bodyCount(); ++k) {
    const std::vector<int>& cols = model.activeColumns(k);
    for (int a = k; a >= 0; a = a == 0 ? -1 : model.joint(a).parent) {
      body[a].subtreeMass += model.body(k).mass();
      body[a].subtreeColumns.insert(body[a].subtreeColumns.end(), cols.begin() + body[k].inheritedColumns, cols.end());
    }
  }
  // Where subtreeCouplings adds, in massExt's upper triangle, on each of the parent's own columns a: the
  // couplings with the parent's own columns up to a, then with the subtree's columns.
  for (int k = 1; k < model.bodyCount(); ++k) {
    const std::vector<int>& cols = model.activeColumns(model.joint(k).parent);
    const int own = body[model.joint(k).parent].inheritedColumns, na = static_cast<int>(cols.size());
    for (int a = own; a < na; ++a) {
      for (int c = own; c <= a; ++c) body[k].couplingIndex.push_back(upper(cols[c], cols[a]));
      for (int c : body[k].subtreeColumns) body[k].couplingIndex.push_back(upper(c, cols[a]));
    }
  }
  massExt = modalMass = MatrixX<S>::Zero(nc, nc);
  for (int k = 0; k < model.bodyCount(); ++k) {
    const BodyModel& bm = model.body(k);
    const std::vector<int>& cols = model.activeColumns(k);
    const int nk = bm.modeCount(), ng = static_cast<int>(cols.size()) - nk;
    if (bm.deploying()) continue;
    for (int s = 0; s < nk; ++s)
      for (int r = 0; r <= s; ++r) modalMass(cols[ng + r], cols[ng + s]) = bm.integrals().modalMass(r, s);
  }
  momentum = angularColumns = Eigen::Matrix<S, 3, Eigen::Dynamic>::Zero(3, nc);
  forceExt = qdExt = qddExt = scratchExt = VectorX<S>::Zero(nc);
  prescribedAcc = VectorX<S>::Zero(model.prescribedCount());
  rhs = qdd = scratchQ = VectorX<S>::Zero(n);
  configurationRate = VectorX<S>::Zero(model.configurationCount());
  flexibleRhs = MatrixX<S>::Zero(n - 3, 4);
  slewAngle = Eigen::VectorXd::Zero(model.slewBodies().size());
  slewTorque = VectorX<S>::Zero(model.slewBodies().size());
}

// ∫ (o + C u)(o + C u)^T dm = o h^T + h o^T + C N C^T with h = m o / 2 + C S (BodyStateT::first, m o + C S,
// is set with the centre of mass), symmetric, so its upper triangle, then mirrored; the resultant C f
// and the torque o x (C f) + C tau of the generalized forces. B_c carries F_c (C = E, o = 0): its N, f, tau.
template <class S> void ownSums(const Model& model, int k, BodyStateT<S>& b) {
  if (k == 0) {
    b.moments = b.N;
    b.resultant = b.force.template head<3>();
    b.torque = b.force.template segment<3>(3);
    return;
  }
  const Vec3<S> h = b.first - (0.5 * model.body(k).mass()) * b.o;
  const Mat3<S> CNC = (b.C * b.N) * b.C.transpose();
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r <= c; ++r) b.moments(r, c) = b.o(r) * h(c) + h(r) * b.o(c) + CNC(r, c);
  b.moments(1, 0) = b.moments(0, 1);
  b.moments(2, 0) = b.moments(0, 2);
  b.moments(2, 1) = b.moments(1, 2);
  b.resultant = b.C * b.force.template head<3>();
  b.torque = b.o.cross(b.resultant) + b.C * b.force.template segment<3>(3);
}

namespace {

// Eq. (4.6)'s last term as the thesis adds it: (m'/m) dT/dq_dot, with m the
// deployed mass of the deploying appendages. It is not a consequence of the
// material's motion (the default model conserves angular momentum without it);
// configurations ask for it with deployment_model: thesis.
template <class S> double thesisMassRate(const Model& model, const DataT<S>& d) {
  double mass = 0, rate = 0;
  for (int k : model.deployBodies()) {
    mass += model.body(k).lineDensity() * d.body[k].length;
    rate += model.body(k).lineDensity() * d.body[k].lengthRate;
  }
  return mass > 0 ? rate / mass : 0.0;
}

// x := 0 by a fill of its storage (fewer instructions than setZero's assignment loop).
template <class X> void clear(Eigen::PlainObjectBase<X>& x) {
  std::fill_n(x.data(), x.size(), typename X::Scalar(0));
}

// Whether every value (the real parts of dual numbers) is finite.
template <class X> bool finiteValues(const Eigen::DenseBase<X>& x) {
  return x.unaryExpr([](const typename X::Scalar& z) { return scalarValue(z); }).allFinite();
}

// The thesis_appendage scope: m'/m of body k (its deployed mass rho l, so l_dot / l), 0 otherwise.
template <class S>
double thesisAppendageRate(const Model& model, int k, const BodyStateT<S>& b) {
  const Spacecraft& sc = model.spacecraft();
  if (!sc.thesisMassRate || sc.massRateScope != Spacecraft::MassRateScope::Appendage) return 0.0;
  return model.body(k).deploying() ? b.lengthRate / b.length : 0.0;
}

// The root columns' rows and columns of the mass matrix (its upper triangle), their momentum
// columns and their generalized forces, when every body moves on root column a at t_a x r
// (Model::rootFromMoments), t_a the column's angular velocity in F_c (E's columns and X_s: the
// root's partial velocities), instead of each body's share over its own columns:
//   Σ ∫ (t_a x r).(t_b x r) dm = t_a^T I t_b,  I = tr(R) E - R,  Σ ∫ t_a x r dm = t_a x (M cm),
// R = Σ ∫ r r^T dm about O_c (DataT::secondMoments); with any other column c of partial velocities v_c,
//   Σ ∫ (t_a x r).v_c dm = t_a . Σ ∫ r x v_c dm  (DataT::angularColumns),
// and the generalized force Σ ∫ (t_a x r).f dm = t_a . (the forces' torque about O_c: B_c's subtree
// torque, subtreeCouplings).
template <class S> void rootBlock(const Model& model, DataT<S>& d) {
  using Turns = Eigen::Matrix<S, 3, kRootColumns>;
  const Turns t = d.body[0].JL.template block<3, kRootColumns>(3, 0);
  const Turns inertiaT = inertiaOf(d.secondMoments) * t;
  const Vec3<S> first = model.totalMass() * d.cm;
  const int n = model.coordinateCount(), nc = static_cast<int>(d.massExt.cols()), column[kRootColumns] = {0, 1, 2, n};
  for (int b = 0; b < kRootColumns; ++b) {
    for (int a = 0; a <= b; ++a) d.massExt(column[a], column[b]) += t.col(a).dot(inertiaT.col(b));
    d.momentum.col(column[b]) += t.col(b).cross(first);
    d.forceExt(column[b]) += t.col(b).dot(d.body[0].torque);
  }
  for (int c = 3; c < nc; ++c) {  // the other columns, each with the four root columns
    if (c == n) continue;
    const Vec3<S> moment = d.angularColumns.col(c);
    for (int b = 0; b < kRootColumns; ++b)
      d.massExt(std::min(c, column[b]), std::max(c, column[b])) += t.col(b).dot(moment);
  }
}

// With Model::rootFromMoments: children before parents, each body's subtree sums go to its parent's;
// B_c's are the whole tree's (DataT::secondMoments). On a column a its parent owns, body k and its
// descendants move as one rigid body: at r (F_c, about O_c) v_a + omega_a x r, omega_a = C Omega_a and
// v_a = C V_a + o x omega_a from k's partial velocities (V_a, Omega_a). So, with the subtree's mass m,
// first moment h = Σ ∫ r dm and inertia I = tr(R) E - R about O_c (Eq. 2.36), its share of column a's
//   momentum  Σ ∫ (v_a + omega_a x r) dm = m v_a + omega_a x h,
//   moment    Σ ∫ r x (v_a + omega_a x r) dm = h x v_a + I omega_a,
// its couplings with the parent's own columns b, Σ ∫ (v_b + omega_b x r).(v_a + omega_a x r) dm =
// v_b . momentum + omega_b . moment, with the columns c its bodies own, v_a . U_c + omega_a . H_c
// (DataT::momentum and angularColumns, complete: their bodies come first), and its generalized force
// v_a . resultant + omega_a . torque. Their own partial velocities on the columns they inherit are
// never formed.
template <class S> void subtreeCouplings(const Model& model, DataT<S>& d) {
  using Vector3 = Vec3<S>;
  for (auto k = model.treeOrder().rbegin(); k != model.treeOrder().rend(); ++k) {
    if (*k == 0) continue;
    BodyStateT<S>& b = d.body[*k];
    const int p = model.joint(*k).parent;
    BodyStateT<S>& parent = d.body[p];
    parent.first += b.first;
    parent.moments += b.moments;
    parent.resultant += b.resultant;
    parent.torque += b.torque;
    const std::vector<int>& cols = model.activeColumns(p);
    const int own = parent.inheritedColumns, na = static_cast<int>(cols.size());
    if (own == na) continue;
    const Mat3<S> inertia = inertiaOf(b.moments);
    S* mass = d.massExt.data();
    const int* index = b.couplingIndex.data();  // (in the order of the loops below)
    for (int a = own; a < na; ++a) {
      const Vector3 w = b.C * b.JL.col(a).template segment<3>(3);
      const Vector3 v = b.C * b.JL.col(a).template head<3>() + b.o.cross(w);
      b.parentTwists.col(a - own).template head<3>() = v;
      b.parentTwists.col(a - own).template tail<3>() = w;
      const Vector3 linear = b.subtreeMass * v + w.cross(b.first), angular = b.first.cross(v) + inertia * w;
      d.momentum.col(cols[a]) += linear;
      d.angularColumns.col(cols[a]) += angular;
      for (int c = own; c <= a; ++c) {
        const auto twist = b.parentTwists.col(c - own);
        mass[*index++] += twist.template head<3>().dot(linear) + twist.template tail<3>().dot(angular);
      }
      for (int c : b.subtreeColumns) mass[*index++] += v.dot(d.momentum.col(c)) + w.dot(d.angularColumns.col(c));
      d.forceExt(cols[a]) += v.dot(b.resultant) + w.dot(b.torque);
    }
  }
  d.secondMoments = d.body[0].moments;
}

}  // namespace

template <class S>
bool evaluate(const Model& model, DataT<S>& d, double t, const Eigen::Ref<const typename DataT<S>::Vector>& q,
              const Eigen::Ref<const typename DataT<S>::Vector>& qd, const InputsT<S>& inputs) {
  using Vector3 = Vec3<S>;
  using Matrix3 = Mat3<S>;
  const int n = model.coordinateCount(), np = model.prescribedCount();
  if (t != d.t) {
    d.t = t;
    d.orbit = model.orbit().at(t);
    d.sunOrbit = sunInOrbitFrame(model.spacecraft().orbit, d.orbit.theta);
    // Prescribed motion: theta and the slew angles with their rates and accelerations.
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
      BodyStateT<S>& b = d.body[k];
      const int col = model.deployColumn(k);
      b.length = bm.deployStartLength() + bm.deployProfile().angle(t);
      b.lengthRate = bm.deployProfile().rate(t);
      d.qdExt(col) = b.lengthRate;
      d.prescribedAcc(col - n) = bm.deployProfile().acceleration(t);
      bm.integralsAt(b.length, b.integrals);
    }
    if (model.environmentActive())
      d.environment = environmentAt(model.spacecraft(), d.orbit, sunInOrbitFrame(model.spacecraft().orbit, d.orbit.theta));
  }
  std::copy_n(qd.data(), n, d.qdExt.data());  // (vectors copied by std::copy_n: fewer instructions than Eigen's)
  if (model.quaternion()) {  // the speeds are omega itself: E = identity
    d.attitudeMatrix = quaternionMatrix<S>(q.template head<4>());
    d.E.setIdentity();
    d.Edot.setZero();
    d.configurationRate.template head<4>() = quaternionRate<S>(q.template head<4>(), qd.template head<3>());
    std::copy_n(qd.data() + 3, n - 3, d.configurationRate.data() + 4);  // the modal rates
  } else {
    std::copy_n(qd.data(), n, d.configurationRate.data());
    const AttitudeTrig<S> trig(q(0), q(1), q(2));
    d.attitudeMatrix = attitudeMatrix(trig);
    d.E = eulerRateMatrix(trig);
    d.Edot = eulerRateMatrixDot(trig, qd(1), qd(2));
  }
  d.sun = d.attitudeMatrix.transpose() * d.sunOrbit;
  frameKinematics(model, d, q, qd);

  // Instantaneous centre of mass (Eq. 2.11).
  const double M = model.totalMass();
  d.cm.setZero();
  for (int k = 0; k < model.bodyCount(); ++k) {
    BodyStateT<S>& b = d.body[k];
    b.first = model.body(k).mass() * b.o + b.C * b.S;
    d.cm += b.first;
  }
  d.cm /= M;
  d.l = d.attitudeMatrix.row(1).transpose();  // Eq. (2.39): the local vertical Y_s in F_c

  const int nc = static_cast<int>(d.massExt.cols());
  std::copy_n(d.modalMass.data(), d.modalMass.size(), d.massExt.data());  // (its upper triangle; mirrored below)
  clear(d.momentum);
  if (model.rootFromMoments()) clear(d.angularColumns);
  clear(d.forceExt);
  d.cmAccel0.setZero();
  d.solarForce.setZero();
  d.solarTorque.setZero();
  d.dragForce.setZero();
  d.dragTorque.setZero();
  const Vector3 wind = d.attitudeMatrix.transpose() * d.environment.wind.template cast<S>();  // F_c
  for (int k = 0; k < model.bodyCount(); ++k) {
    const BodyModel& bm = model.body(k);
    BodyStateT<S>& b = d.body[k];
    // Kane projection on the columns the body's motion depends on.
    const std::vector<int>& cols = model.activeColumns(k);
    const int nk = bm.modeCount(), rows = 6 + bm.shapeCount(), na = static_cast<int>(cols.size()), ng = na - nk;
    const int skipped = model.rootFromMoments() ? b.inheritedColumns : 0;  // (subtreeCouplings, rootBlock below)
    if (skipped < ng) projectMassMatrix(bm, b, skipped);  // (on the modal columns: what Mk holds)
    d.cmAccel0 += bodyForce(bm, b, d.l, d.cm, d.orbit.muOverR3);
    const BodySpec& spec = model.spacecraft().bodies[k];
    if (model.environmentActive() && spec.surface.active) {
      const double length = bm.deploying() ? b.length : bm.fullLength();
      const double extent = spec.kind == BodyKind::Plate ? length * bm.width() : length;
      SurfaceLoad<S> solar, drag;
      surfaceLoads(spec, bm, integralsOf(bm, b), extent, b.S, b.sun, Vector3(b.C.transpose() * wind), d.environment,
                   b.force, solar, drag);
      const Vector3 Fs = b.C * solar.force, Fd = b.C * drag.force;
      d.solarForce += Fs;
      d.solarTorque += b.o.cross(Fs) + b.C * solar.torque;
      d.dragForce += Fd;
      d.dragTorque += b.o.cross(Fd) + b.C * drag.torque;
    }
    if (skipped) ownSums(model, k, b);
    // JL^T force: on the modal columns the force's modal rows (on the skipped columns: subtreeCouplings).
    for (int c = skipped; c < ng; ++c) b.JF(c) = b.JL.col(c).template head<6>().dot(b.force.template head<6>());
    if (rows > 6 + nk)  // thermal and deployment rows
      for (int c = skipped; c < ng; ++c)
        for (int x = 6 + nk; x < rows; ++x) b.JF(c) += b.JL(x, c) * b.force(x);
    for (int s = 0; s < nk; ++s) b.JF(ng + s) = b.force(6 + s);
    // deployment_model: thesis_appendage: Eq. (4.6)'s (m'/m) dT/dq_dot per deploying body, with the body's
    // own generalized momenta (J^T M_k J q_dot) and m its deployed mass, so m'/m = l_dot / l.
    const double ownMassRate = thesisAppendageRate(model, k, b);
    if (ownMassRate != 0.0)
      for (int c = 0; c < na; ++c)
        if (cols[c] < n)
          for (int r = 0; r < na; ++r)
            b.JF(c) -= ownMassRate * projectedMass(b, ng, std::min(r, c), std::max(r, c)) * d.qdExt(cols[r]);
    // The other columns: MJJ's entries off the skipped rows (between two modal columns, unless the
    // body deploys, DataT::modalMass holds them), the momentum and (with skipped columns) the moment
    // of momentum about O_c, o x (C MJ_V) + C MJ_Omega.
    S* mass = d.massExt.data();
    for (int c = skipped; c < na; ++c) {
      d.forceExt(cols[c]) += b.JF(c);
      const int* index = b.massIndex.data() + c * (c + 1) / 2;  // column c's rows 0..c
      const S* mjj = &b.MJJ(0, c);
      for (int r = skipped, last = std::min(c, ng - 1); r <= last; ++r) mass[index[r]] += mjj[r];
      if (c >= ng && bm.deploying())
        for (int r = ng; r <= c; ++r) mass[index[r]] += b.Mk(6 + r - ng, c - ng);
      const S* mj = projectedColumn(b, ng, c);
      const Vector3 linear = b.C * Eigen::Map<const Vector3>(mj);
      d.momentum.col(cols[c]) += linear;
      if (skipped) d.angularColumns.col(cols[c]) += b.o.cross(linear) + b.C * Eigen::Map<const Vector3>(mj + 3);
    }
  }
  if (model.rootFromMoments()) {
    subtreeCouplings(model, d);
    rootBlock(model, d);
  }
  // Kinetic energy relative to the moving centre of mass: subtract the motion
  // of C^f (DESIGN §4.2), i.e. a point mass -M at the centre of mass.
  for (int c = 0; c < nc; ++c) {  // symmetric: the upper triangle, and its mirror
    const Vector3 mc = d.momentum.col(c) / M;
    for (int r = 0; r <= c; ++r) d.massExt(c, r) = d.massExt(r, c) -= d.momentum.col(r).dot(mc);
  }
  d.forceExt.noalias() += (1.0 / M) * d.momentum.transpose().lazyProduct(d.cmAccel0);
  if (model.environmentActive()) {
    // External loads do virtual work on the motion relative to C^f: Q -= (∂v_cm/∂q_d)^T F.
    d.forceExt.noalias() -= (1.0 / M) * d.momentum.transpose().lazyProduct(d.solarForce + d.dragForce);
    d.solarTorque -= d.cm.cross(d.solarForce);
    d.dragTorque -= d.cm.cross(d.dragForce);
  }

  // Applied forces: control torques.
  std::copy_n(d.forceExt.data(), n, d.rhs.data());
  d.rhs.noalias() -= d.massExt.topRightCorner(n, np).lazyProduct(d.prescribedAcc);
  const Matrix3& E = d.E;
  d.rhs.template head<3>() += inputs.generalizedTorque + E.transpose() * inputs.bodyTorque;

  if (model.spacecraft().thesisMassRate) {
    d.scratchExt.noalias() = d.massExt * d.qdExt;  // generalized momenta dT/dq_dot (and of the prescribed motion)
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

  if (!d.solver.compute(d.massExt.topLeftCorner(n, n), d.momentum.leftCols(n), M)) return false;  // tree_solver.hpp
  std::copy_n(d.rhs.data(), n, d.qdd.data());
  d.solver.solveInPlace(d.qdd);
  std::copy_n(d.qdd.data(), n, d.qddExt.data());
  std::copy_n(d.prescribedAcc.data(), np, d.qddExt.data() + n);
  d.inputs = inputs;
  d.reducedValid = d.outputsValid = false;
  return finiteValues(d.qdd);
}

template void ownSums(const Model&, int, BodyState&);
template void ownSums(const Model&, int, BodyStateT<DualNumber>&);
template struct DataT<double>;
template struct DataT<DualNumber>;
template bool evaluate(const Model&, Data&, double, const Eigen::Ref<const Eigen::VectorXd>&,
                       const Eigen::Ref<const Eigen::VectorXd>&, const Inputs&);
template bool evaluate(const Model&, DataT<DualNumber>&, double, const Eigen::Ref<const VectorX<DualNumber>>&,
                       const Eigen::Ref<const VectorX<DualNumber>>&, const InputsT<DualNumber>&);

}  // namespace orbiflex
