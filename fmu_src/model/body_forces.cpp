#include "body_forces.hpp"

#include "kinematics.hpp"
#include "rotation.hpp"

namespace orbiflex {

// Body mass matrix in the local frame over (V, Omega, zeta_dot):
//   [ m E      -[S]x    ∫Phi      ]
//   [ [S]x      J       ∫u x Phi  ]
//   [ ∫Phi^T   (.)^T    ∫Phi^T Phi ]
// Mk holds its columns over zeta_dot alone, (6 + nz) x nz (it is symmetric: projectMassMatrix
// reads its rows over (V, Omega) from them, and applies the rigid 6 x 6 block from m, S and N). Of these,
// ∫Phi and ∫Phi^T Phi are constant unless the body deploys: DataT's constructor writes
// them (massMatrixConstants), and frameKinematics ∫u x Phi with the shape integrals.
template <class S> void massMatrixConstants(const ShapeIntegrals& I, BodyStateT<S>& b) {
  const int nz = static_cast<int>(I.S1.cols());
  for (int r = 0; r < nz; ++r) b.Mk.template block<3, 1>(0, r) = I.S1.col(r).template cast<S>();
  b.Mk.bottomRightCorner(nz, nz) = I.modalMass.cast<S>();
}

namespace {
// a x b read component by component, in the sums it enters. Eigen's a.cross(b) is a vector stored one
// component at a time, and the vectorized sums it enters load two components at once: a load the
// processor cannot forward from the two stores before it, so it waits until they reach the cache.
// An expression without packet access makes the sums it enters be formed component by component.
// It holds a and b by reference: named vectors that outlive the expression.
template <class S> struct CrossProduct {
  const Vec3<S>& a;
  const Vec3<S>& b;
  S operator()(Eigen::Index i) const {
    const int j = (static_cast<int>(i) + 1) % 3, k = (static_cast<int>(i) + 2) % 3;
    return a(j) * b(k) - a(k) * b(j);
  }
};
template <class S> auto crossOf(const Vec3<S>& a, const Vec3<S>& b) {
  return Vec3<S>::NullaryExpr(CrossProduct<S>{a, b});
}

// The rigid rows of Mk times (V, Omega) = x: [m V - S x Omega; S x V + J Omega], each row summed
// in the order of the columns of the dense block without its zeros.
template <class S, class Out>
void rigidMass(double m, const Vec3<S>& s, const Mat3<S>& J, const Eigen::Matrix<S, 6, 1>& x, Out& out) {
  out(0) = m * x(0) + s(2) * x(4) - s(1) * x(5);
  out(1) = m * x(1) - s(2) * x(3) + s(0) * x(5);
  out(2) = m * x(2) + s(1) * x(3) - s(0) * x(4);
  out(3) = -s(2) * x(1) + s(1) * x(2) + J(0, 0) * x(3) + J(0, 1) * x(4) + J(0, 2) * x(5);
  out(4) = s(2) * x(0) - s(0) * x(2) + J(1, 0) * x(3) + J(1, 1) * x(4) + J(1, 2) * x(5);
  out(5) = -s(1) * x(0) + s(0) * x(1) + J(2, 0) * x(3) + J(2, 1) * x(4) + J(2, 2) * x(5);
}
}  // namespace

// Kane's projection of the body mass matrix on the body's active columns,
// MJ = Mk JL and MJJ = JL^T Mk JL (its upper triangle). The columns are
// (Model::activeColumns) the ng general ones (the parent's, the body's slew
// and deployment), on which the body's modal rows of JL are zero, then its nk
// modal ones, on which JL is the unit vector of the mode: there MJ is the
// column of Mk and MJJ a row of MJ or the modal mass, and what Mk holds is not
// copied (projectedColumn and projectedMass read it there). Rows of JL: 6 rigid
// (V, Omega), nk modal, nx thermal and deployment. The first `skipped` columns
// (those the body inherits from its parent, when their rows and columns come from the
// moments of the subtrees: Model::rootFromMoments, dynamics.cpp's subtreeCouplings and
// rootBlock) are left out of MJ and of MJJ's rows and columns.

template <class S> void projectMassMatrix(const BodyModel& bm, BodyStateT<S>& b, int skipped) {
  const int nk = bm.modeCount(), rows = 6 + bm.shapeCount();
  const int na = static_cast<int>(b.JL.cols()), ng = na - nk;
  const bool extra = rows > 6 + nk;  // thermal or deployment rows
  const double m = bm.mass();
  const Mat3<S> J = b.N.trace() * Mat3<S>::Identity() - b.N;  // Eq. (2.36)
  const Vec3<S> moment = b.S;  // a copy the stores to MJ cannot alias: it stays in registers
  using Column6 = Eigen::Map<const Eigen::Matrix<S, 6, 1>>;
  const S* jl = b.JL.data();
  const S* mk = b.Mk.data();
  S* mjj = b.MJJ.data();
  for (int c = skipped; c < ng; ++c) {
    auto mj = b.MJ.col(c);
    const Eigen::Matrix<S, 6, 1> rigid = Column6(jl + c * rows);
    rigidMass(m, moment, J, rigid, mj);
    for (int i = 6; i < rows; ++i) mj(i) = Column6(mk + (i - 6) * rows).dot(rigid);  // Mk is symmetric
    if (extra)
      for (int x = 6 + nk; x < rows; ++x) mj += b.Mk.col(x - 6) * b.JL(x, c);
    for (int s = 0; s < nk; ++s) mjj[c + (ng + s) * na] = mj(6 + s);
    const Eigen::Matrix<S, 6, 1> mjRigid = mj.template head<6>();
    for (int r = skipped; r <= c; ++r) mjj[r + c * na] = Column6(jl + r * rows).dot(mjRigid);
    if (extra)
      for (int r = skipped; r <= c; ++r)
        for (int x = 6 + nk; x < rows; ++x) b.MJJ(r, c) += b.JL(x, r) * mj(x);
  }
}

// Kane's generalized force of body k, local frame (V, Omega, zeta rows):
// gravity-gradient field f = -mu/R^3 (E - 3 l l^T) r per unit mass (from
// Eq. 2.38), strain energy (Eq. 2.40) and modal damping, minus the
// velocity-dependent inertia force ∫ (partial v) . a0 dm with
//   a0 = A0 + alpha0 x u + Omega x (Omega x u) + 2 Omega x Phi zeta_d + Phi zeta_dd0.
// Returns the body's ∫ a0 dm in F_c for the centre-of-mass correction.
template <class S>
Vec3<S> bodyForce(const BodyModel& bm, BodyStateT<S>& b, const Vec3<S>& l, const Vec3<S>& cm, double muOverR3) {
  using Vector3 = Vec3<S>;
  using Matrix3 = Mat3<S>;
  const int nk = bm.modeCount(), nz = bm.shapeCount();
  const ShapeIntegrals& I = integralsOf(bm, b);
  const Vector3 &A0 = b.A0, &al0 = b.alpha0, &W = b.W;
  const double m = bm.mass();
  const Vector3 WS = W.cross(b.S);
  Vector3 F0 = m * A0 + crossOf(al0, b.S) + crossOf(W, WS);
  // With J = tr(N) E - N (Eq. 2.36): J alpha0 = tr(N) alpha0 - N alpha0 and Omega x J Omega = -Omega x N Omega.
  const S trN = b.N.trace();
  const Vector3 NW = b.N * W;
  Vector3 T0 = crossOf(b.S, A0) + trN * al0 - b.N * al0 - crossOf(W, NW);
  if (nz > 0) {  // the deformation rates' terms (a rigid body has none)
    // One pass over the shape columns: ∫ Phi zeta_d dm, ∫ Phi zeta_dd0 dm, ∫ (Phi zeta_d) u^T dm, ∫ u x Phi zeta_dd0 dm.
    Vector3 S1v = Vector3::Zero(), S1a = Vector3::Zero(), Hacc = Vector3::Zero();
    Matrix3 Nv = Matrix3::Zero();
    for (int r = 0; r < nz; ++r) {
      const S zd = b.zetaDot(r), za = b.zetaAcc0(r);
      S1v += zd * I.S1.col(r);
      S1a += za * I.S1.col(r);
      Nv += zd * b.P[r];
      Hacc += za * b.Mk.template block<3, 1>(3, r);  // ∫ u x Phi_r dm
    }
    F0 += 2.0 * crossOf(W, S1v);
    F0 += S1a;
    T0 += 2.0 * (Nv.trace() * W - Nv * W);
    T0 += Hacc;
  }
  // Material entering (or leaving) a deploying body at its root changes its
  // velocity by l_d e_x: the momentum flux rho l_d^2 e_x acts at u = 0.
  if (bm.deploying()) F0(0) += bm.lineDensity() * b.lengthRate * b.lengthRate;
  const Vector3 cmAccel0 = b.C * F0;  // the body's ∫ a0 dm in F_c, the result

  // Gravity gradient with G = E - 3 lk lk^T applied by its dyad.
  const Vector3 lk = b.C.transpose() * l, d = b.C.transpose() * (b.o - cm), Nl = b.N.transpose() * lk;
  const Vector3 dG = d - 3.0 * lk.dot(d) * lk;
  const double g = -muOverR3;
  b.force.template head<3>() = g * (m * dG + b.S - 3.0 * lk.dot(b.S) * lk) - F0;
  // axial(G N) = axial(N) - 3 (N^T lk) x lk
  b.force.template segment<3>(3) = g * (crossOf(b.S, dG) + axial<S>(b.N) - 3.0 * crossOf(Nl, lk)) - T0;
  b.elasticEnergy = 0;
  if (nz == 0) return cmAccel0;
  // Modal rows: gravity minus inertia, S1_r . (g dG - A0) + Z : P_r with
  // Z = g G - [alpha0]x - [Omega]x^2 = (g + Omega.Omega) E - 3 g lk lk^T - Omega Omega^T - [alpha0]x.
  const Vector3 Y = g * dG - A0;
  const Matrix3 Z = (g + W.squaredNorm()) * Matrix3::Identity() - (3.0 * g) * lk * lk.transpose() - W * W.transpose() -
                    skew(al0);
  for (int r = 0; r < nz; ++r) {
    // Σ_s zeta_d_s tr([Omega]x Q_sr) = -Omega . Σ_s zeta_d_s axial(Q_sr), over the couplings' nonzero terms;
    // the stiffness and modal-mass rows likewise; the modal damping is diagonal.
    S spin = 0;  // Omega . Σ_s zeta_d_s axial(Q_sr)
    for (const ModeCoupling::Term& t : I.spinTerms.of(r)) spin += W(t.target) * (b.zetaDot(t.source) * t.value);
    S stiffness = 0, modal = 0;
    for (const ModeCoupling::Term& t : I.KTerms.of(r)) stiffness += t.value * b.zeta(t.source);
    for (const ModeCoupling::Term& t : I.massTerms.of(r)) modal += t.value * b.zetaAcc0(t.source);
    const S damping = r < nk ? I.C(r, r) * b.zetaDot(r) : S(0);
    b.elasticEnergy += 0.5 * b.zeta(r) * stiffness;  // Eq. (2.40): U_e = zeta^T K zeta / 2
    b.force(6 + r) = I.S1.col(r).dot(Y) + Z.cwiseProduct(b.P[r]).sum() + 2.0 * spin - modal - stiffness - damping;
  }
  return cmAccel0;
}

template void massMatrixConstants(const ShapeIntegrals&, BodyState&);
template void massMatrixConstants(const ShapeIntegrals&, BodyStateT<DualNumber>&);
template void projectMassMatrix(const BodyModel&, BodyState&, int);
template void projectMassMatrix(const BodyModel&, BodyStateT<DualNumber>&, int);
template Eigen::Vector3d bodyForce(const BodyModel&, BodyState&, const Eigen::Vector3d&, const Eigen::Vector3d&, double);
template Vec3<DualNumber> bodyForce(const BodyModel&, BodyStateT<DualNumber>&, const Vec3<DualNumber>&,
                                    const Vec3<DualNumber>&, double);

}  // namespace orbiflex
