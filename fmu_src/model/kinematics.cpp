#include "kinematics.hpp"

#include <cmath>

#include "body_forces.hpp"
#include "rotation.hpp"

namespace orbiflex {

namespace {

// sin and cos of an elastic joint angle. These are small: below 1/32 rad the Taylor
// series to a^9 and a^8 leave out less than 1e-21 relative and round to within an ulp
// (1.7e-16 relative at most, the library 1.1e-16) at a fraction of the library's cost;
// larger angles go to the library. (Returned by value: in registers, where references
// would go through memory when the function is not inlined.)
struct SineCosine {
  double s, c;
};
SineCosine sineCosine(double a) {
  if (std::abs(a) >= 0.03125) return {std::sin(a), std::cos(a)};
  const double a2 = a * a;
  return {a * (1.0 - a2 * (1.0 / 6.0 - a2 * (1.0 / 120.0 - a2 * (1.0 / 5040.0 - a2 * (1.0 / 362880.0))))),
          1.0 - a2 * (0.5 - a2 * (1.0 / 24.0 - a2 * (1.0 / 720.0 - a2 * (1.0 / 40320.0))))};
}
void sinCos(double a, double& s, double& c) {
  const SineCosine t = sineCosine(a);
  s = t.s;
  c = t.c;
}
void sinCos(const DualNumber& a, DualNumber& s, DualNumber& c) {
  double sv, cv;
  sinCos(a.v, sv, cv);
  s = DualNumber(sv, a.d * cv);
  c = DualNumber(cv, -a.d * sv);
}

// Thermal amplitudes c = u_axis / l* = -s_axis / l* of body k (Eqs. 2.17-2.18):
// the member bows along u = -s, the direction the radiation travels, away from
// the sun s; their partial velocities and their acceleration with q_dd = 0.
// The sun is fixed in inertial space, so s_dot = s x Omega (local components).
template <class S> void thermalAmplitudes(const BodyModel& bm, BodyStateT<S>& b) {
  const int nk = bm.modeCount();
  if (bm.thermalCount() == 0) return;
  const Vec3<S> sDot = b.sun.cross(b.W);
  const Vec3<S> sAcc0 = sDot.cross(b.W) + b.sun.cross(b.alpha0);
  const double k = -1.0 / bm.thermalLength();
  for (int r = 0; r < bm.thermalCount(); ++r) {
    const int a = bm.thermalAxis(r);
    b.zeta(nk + r) = k * b.sun(a);
    b.zetaDot(nk + r) = k * sDot(a);
    b.zetaAcc0(nk + r) = k * sAcc0(a);
    // partial velocities: row a of [s]x applied to the local angular-velocity rows
    const int a1 = (a + 1) % 3, a2 = (a + 2) % 3;
    for (int c = 0; c < b.JL.cols(); ++c) b.JL(6 + nk + r, c) = k * (b.sun(a1) * b.JL(3 + a2, c) - b.sun(a2) * b.JL(3 + a1, c));
  }
}

// Coefficients of the material velocity fields of a deploying body (Eq. 4.7):
// e_x moves at l_d, G_r at l_d eta_r / l (partial velocity eta_r / l in the
// length column); the acceleration adds 2 (l_d/l) eta_d_r G_r + (l_d/l)^2 eta_r H_r.
template <class S> void deploymentRates(const Model& model, int k, const BodyModel& bm, BodyStateT<S>& b) {
  const int n = bm.modeCount(), e = bm.deployFirstColumn(), col = model.activePosition(k, model.deployColumn(k));
  const double rate = b.lengthRate / b.length;
  b.zetaDot(e) = b.lengthRate;
  for (int r = 0; r < n; ++r) {
    b.zetaDot(e + 1 + r) = rate * b.zeta(r);
    b.JL(6 + e + 1 + r, col) = b.zeta(r) / b.length;
    b.zetaAcc0(e + 1 + r) = 2.0 * rate * b.zetaDot(r);
    b.zetaAcc0(e + 1 + n + r) = rate * rate * b.zeta(r);
  }
}

}  // namespace

// Position-level kinematics and partial velocities of every body frame,
// parents before children. Root: F_c itself, omega = E alpha_d + theta_d X_s
// (Eq. 2.2; with a quaternion E = identity and alpha_d = omega relative to F_s). Child k of p at the attach point a:
//   o_k = o_p + C_p x,  x = a + Phi_p(a) zeta_p                          (Eq. 2.9)
//   C_k = C_p R,  R = Rz(th_z) Ry(th_y) Rx(th_x) R_k Rslew(mu),  th = Theta_p(a) zeta_p  (Eqs. 2.30-2.32)
// with the angular velocity and the velocity-dependent parts of the accelerations
// in the body's own frame (R^T of the parent's; the origin's velocity itself is
// never needed). The local partial velocities
// over the parent's columns (the first of the body's, Model::activeColumns)
// follow from the parent's local ones (V_p, W_p, Z_p):
//   V_k = R^T (V_p + W_p x x + Phi_p(a) Z_p),  W_k = R^T (W_p + G Theta_p(a) Z_p);
// over its own columns they are constant (set in DataT) but for the thermal
// and deployment rows.
template <class S>
void frameKinematics(const Model& model, DataT<S>& d, const Eigen::Ref<const VectorX<S>>& q,
                     const Eigen::Ref<const VectorX<S>>& qd) {
  using Vector3 = Vec3<S>;
  using Matrix3 = Mat3<S>;
  const int n = model.coordinateCount();
  const Matrix3& E = d.E;
  const Vector3 attitudeRate = qd.template head<3>(), omegaRel = E * attitudeRate;
  const Vector3 normal = d.attitudeMatrix.row(0).transpose();  // X_s, the orbit normal, in F_c
  const double thetaDot = d.orbit.thetaDot;

  for (int k : model.treeOrder()) {
    BodyStateT<S>& b = d.body[k];
    const BodyModel& bm = model.body(k);
    const int nk = bm.modeCount();
    if (k == 0) {  // columns pitch, roll, yaw, theta first; V = 0 on all
      b.C.setIdentity();
      b.o.setZero();
      b.JL.template block<3, 3>(3, 0) = E;
      b.JL.template block<3, 1>(3, 3) = normal;  // theta_d about X_s (E's first column in Euler angles)
      b.W = omegaRel + thetaDot * normal;
      b.A0.setZero();
      // d(X_s)/dt in F_c = X_s x omega_rel
      b.alpha0 = d.Edot * attitudeRate + thetaDot * normal.cross(omegaRel);
    } else {
      const Joint& j = model.joint(k);
      const BodyStateT<S>& p = d.body[j.parent];
      // The parent's shapes and columns.
      const int np = static_cast<int>(j.attachShapes.cols()), na = static_cast<int>(p.JL.cols());
      // The attach point's displacement x - a and the joint's turn th (parent frame) with their rates,
      // one pass over the parent's shapes at a (Joint::attachShapes: displacement over turn); with
      // q_dd = 0 only the parent's thermal and deployment shapes accelerate (its modal zetaAcc0 are 0).
      const int nkp = model.body(j.parent).modeCount();
      // (In 3-vectors: the tail of a 6-vector, read across the stores of its halves, would wait for them.)
      Vector3 xLocal = j.attach, jointVelLocal = Vector3::Zero(), jointAccLocal = Vector3::Zero();
      Vector3 th = Vector3::Zero(), thd = Vector3::Zero(), thAcc = Vector3::Zero();
      for (int s = 0; s < np; ++s) {
        const auto shape = j.attachShapes.col(s);
        const S z = p.zeta(s), zd = p.zetaDot(s);
        xLocal += z * shape.template head<3>();
        th += z * shape.template tail<3>();
        jointVelLocal += zd * shape.template head<3>();
        thd += zd * shape.template tail<3>();
      }
      for (int s = nkp; s < np; ++s) {
        const auto shape = j.attachShapes.col(s);
        jointAccLocal += p.zetaAcc0(s) * shape.template head<3>();
        thAcc += p.zetaAcc0(s) * shape.template tail<3>();
      }
      // The frame's angular velocity and its acceleration with q_dd = 0 (parent frame): the parent's,
      // and the joint's turn if the parent's shapes turn it (else th = 0, R = R_k).
      Vector3 omega = p.W, omegaAcc0 = p.alpha0;
      Matrix3 R;  // Rz(th_z) Ry(th_y) Rx(th_x) R_k (Eq. 2.30), then the slew
      if (j.rotates) {
        // An axis the shapes cannot turn about has th = +0 exactly: sin 0 = 0, cos 0 = 1.
        S cx(1), sx(0), cy(1), sy(0), cz(1), sz(0);
        if (j.turnsAbout[0]) sinCos(th(0), sx, cx);
        if (j.turnsAbout[1]) sinCos(th(1), sy, cy);
        if (j.turnsAbout[2]) sinCos(th(2), sz, cz);
        // Columns of the rate matrix of Rz Ry Rx: omega_F = gx th_x' + gy th_y' + gz th_z' (parent frame),
        // gx = Rz Ry e_x, gy = Rz e_y, gz = e_z; G v summed by these columns.
        const Vector3 gx(cz * cy, sz * cy, -sy), gy(-sz, cz, S(0)), gz = Vector3::UnitZ();
        const auto G = [&](const auto& v) -> Vector3 { return gx * v(0) + gy * v(1) + gz * v(2); };  // G v
        Matrix3 turn;  // Rz(th_z) Ry(th_y) Rx(th_x)
        turn << cz * cy, cz * sy * sx - sz * cx, cz * sy * cx + sz * sx,  //
            sz * cy, sz * sy * sx + cz * cx, sz * sy * cx - cz * sx,     //
            -sy, cy * sx, cy * cx;
        const Vector3 omegaF = G(thd);
        // Its rate with q_dd = 0: G's rate times th', gz th_z' x gy th_y' + (gz th_z' + gy th_y') x gx th_x'
        // (a term of an axis the shapes cannot turn about, th' = +0, left out), and G th''.
        const Vector3 wz = gz * thd(2), wzy = wz + gy * thd(1);
        Vector3 omegaFBias = Vector3::Zero();
        if (j.turnsAbout[2]) omegaFBias = wz.cross(gy * thd(1));
        if (j.turnsAbout[0]) omegaFBias += wzy.cross(gx * thd(0));
        if (nkp < np) omegaFBias += G(thAcc);  // the parent's thermal and deployment shapes accelerate
        omega += omegaF;
        omegaAcc0 = p.alpha0 + p.W.cross(omegaF) + omegaFBias;
        if (j.aligned) R = turn;
        else R.noalias() = turn * j.rigidOrientation.cast<S>();
        // The parent's deformation rates turn the joint at G Theta_p(a) (parent frame).
        for (int s = 0; s < np; ++s) b.jointRotation.col(s) = G(j.attachRotation().col(s));
      } else {
        R = j.rigidOrientation.cast<S>();
      }
      const int col = model.slewColumn(k);
      if (col >= 0) R = R * rotAxis(model.spacecraft().bodies[k].slew.axis, d.slewAngle(col - n - 1));
      const Matrix3 Rt = R.transpose();  // stored: its products are then sums of its columns
      const Vector3 wx = p.W.cross(xLocal);
      b.W.noalias() = Rt * omega;
      b.A0.noalias() = Rt * (p.A0 + p.alpha0.cross(xLocal) + p.W.cross(wx + 2.0 * jointVelLocal) + jointAccLocal);
      b.alpha0.noalias() = Rt * omegaAcc0;
      if (col >= 0) {  // prescribed rotation about the body's own axis (Eq. 2.1's mu) at the slew rate
        const Vector3 e = Vector3::Unit(model.spacecraft().bodies[k].slew.axis) * d.qdExt(col);
        b.alpha0 += b.W.cross(e);
        b.W += e;
      }
      if (j.parent == 0) {  // B_c carries F_c (C = E, o = 0)
        b.C = R;
        b.o = xLocal;
      } else {
        b.C.noalias() = p.C * R;
        b.o = p.o + p.C * xLocal;
      }
      // Over the parent's general columns its modal rows of JL are zero (its thermal and deployment
      // rows are not); over its own modal columns its JL is the unit vector of the mode. The columns
      // the parent inherits are left out when the equations take them from the moments of the
      // subtrees (Model::rootFromMoments: dynamics.cpp's subtreeCouplings and rootBlock).
      const int ngp = na - nkp;
      for (int c = model.rootFromMoments() ? p.inheritedColumns : 0; c < ngp; ++c) {
        const S* parent = &p.JL(0, c);  // a column: V, Omega, zeta_dot rows
        Vector3 v(parent[0], parent[1], parent[2]), w(parent[3], parent[4], parent[5]);
        v += w.cross(xLocal);
        for (int s = nkp; s < np; ++s) v += parent[6 + s] * j.attachDisplacement().col(s);
        if (j.rotates)
          for (int s = nkp; s < np; ++s) w += parent[6 + s] * b.jointRotation.col(s);
        S* own = &b.JL(0, c);
        Eigen::Map<Vector3>(own).noalias() = Rt * v;
        Eigen::Map<Vector3>(own + 3).noalias() = Rt * w;
      }
      for (int r = 0; r < nkp; ++r) {
        S* own = &b.JL(0, ngp + r);
        Eigen::Map<Vector3>(own).noalias() = Rt * j.attachDisplacement().col(r);
        if (j.rotates) Eigen::Map<Vector3>(own + 3).noalias() = Rt * b.jointRotation.col(r);
      }
    }
    if (model.facesSun(k)) b.sun.noalias() = b.C.transpose() * d.sun;
    const int nz = bm.shapeCount();
    if (nz == 0) continue;  // a rigid body: no deformation, and its S = S0 and N = N0 are set in DataT
    for (int r = 0; r < nk; ++r) {
      b.zeta(r) = q(model.configurationOffset(k) + r);
      b.zetaDot(r) = qd(model.offset(k) + r);
    }
    thermalAmplitudes(bm, b);
    if (bm.deploying()) deploymentRates(model, k, bm, b);

    // Deformation-dependent shape integrals, local frame, u = rho + Phi zeta:
    // P_r = P0_r + sum_s zeta_s Q_rs (over Q's nonzero entries).
    const ShapeIntegrals& I = integralsOf(bm, b);
    if (bm.deploying()) massMatrixConstants(I, b);  // Mk's blocks of the present length
    for (int r = 0; r < nz; ++r) {
      Matrix3& P = b.P[r];
      P = I.P0[r].cast<S>();
      S* entry = P.data();
      for (const ModeCoupling::Term& t : I.QTerms.of(r)) entry[t.target] += b.zeta(t.source) * t.value;
    }
  }
  // N = N0 + sum_r zeta_r (P0_r^T + P_r), S = S0 + S1 zeta and the mass matrix's rows ∫ u x Phi_r dm =
  // axial(P_r), once every body's P_r are formed (read in whole right after its entries were added one
  // by one, a P_r would wait for those stores).
  for (int k = 0; k < model.bodyCount(); ++k) {
    BodyStateT<S>& b = d.body[k];
    const BodyModel& bm = model.body(k);
    const int nz = bm.shapeCount();
    if (nz == 0) continue;
    const ShapeIntegrals& I = integralsOf(bm, b);
    b.S = I.S0.cast<S>();
    b.N = I.N0.cast<S>();
    for (int r = 0; r < nz; ++r) {
      const S z = b.zeta(r);
      const Matrix3& P = b.P[r];
      b.S += z * I.S1.col(r);
      b.N += z * (I.P0T[r] + P);
      b.Mk.template block<3, 1>(3, r) = axial(P);
    }
  }
}

template void frameKinematics(const Model&, Data&, const Eigen::Ref<const Eigen::VectorXd>&,
                              const Eigen::Ref<const Eigen::VectorXd>&);
template void frameKinematics(const Model&, DataT<DualNumber>&, const Eigen::Ref<const VectorX<DualNumber>>&,
                              const Eigen::Ref<const VectorX<DualNumber>>&);

}  // namespace orbiflex
