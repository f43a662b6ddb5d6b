// orbiflex-check: C++ checks of the dynamics core that pytest runs.
//   lagrangian CONFIG.json [SAMPLES]  fast Kane assembly vs the Lagrangian
//                                     differentiated by nested dual numbers
//   allocations CONFIG.json           heap allocations per evaluation
//   modes                             boundary conditions of the mode shapes
//   bench CONFIG.json [REPS]          microseconds per evaluation of the core (REPS evaluations, 20000)
//   jacobian CONFIG.json [SAMPLES]    directional derivatives by automatic differentiation
//                                     vs central differences and vs the Lagrangian's M
//   tangent-bench CONFIG.json         microseconds and allocations per directional derivative
//   loads CONFIG.json [SAMPLES]       the environment's generalized forces vs the virtual work of the load
//   slew T0 A0 T1 A1 ... at T ...     a table slew's angle, rate and acceleration
//   integrals CONFIG.json             every body's shape integrals (one JSON line per body)
#include <Eigen/Dense>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <new>
#include <random>
#include <string>

#include "model/consistent_mass.hpp"
#include "model/dual.hpp"
#include "model/dynamics.hpp"
#include "model/environment.hpp"
#include "model/linearization.hpp"
#include "model/model.hpp"
#include "model/modes.hpp"
#include "model/rotation.hpp"
#include "model/variables.hpp"

static std::atomic<long> gAllocations{0};
void* operator new(std::size_t size) {
  ++gAllocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace orbiflex::check {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// True anomaly and its rate as functions of time, differentiable to any
// nesting order through theta_dot = n (1 + e cos theta)^2 / (1 - e^2)^{3/2}.
struct OrbitAD {
  const Orbit& orbit;
  OrbitElements el;
  template <class S> S thetaDot(const S& theta) const {
    using std::cos;
    if (el.frozen) return S(0.0);
    const double e = el.eccentricity;
    const S k = 1.0 + e * cos(theta);
    return orbit.meanMotion() * k * k / std::pow(1.0 - e * e, 1.5);
  }
  double theta(double t) const { return orbit.at(t).theta; }
  template <class T> Dual<T> theta(const Dual<T>& t) const {
    const T th = theta(t.v);
    return {th, thetaDot(th) * t.d};
  }
  template <class S> S muOverR3(const S& theta) const {
    using std::cos;
    const double e = el.eccentricity;
    const S k = 1.0 + e * cos(theta);
    return orbit.meanMotion() * orbit.meanMotion() * k * k * k / std::pow(1.0 - e * e, 3);
  }
};

template <class S> using VecS = Eigen::Matrix<S, Eigen::Dynamic, 1>;

// Eqs. (2.3)-(2.4) as printed (a_1's sin phi read as sin rho): u_hat, the
// direction the solar radiation travels, in F_s. Kept apart from sun.hpp's
// geometric construction so that this path checks it.
template <class S> Vec3<S> radiationInOrbitFrame(const OrbitElements& o, const S& theta) {
  using std::cos; using std::sin;
  const double r = o.ascendingNode, i = o.inclination, w = o.perigeeArgument;
  const double a1 = std::cos(r) * std::cos(w) + std::sin(r) * std::cos(i) * std::sin(w);
  const double a2 = std::cos(r) * std::sin(w) - std::sin(r) * std::cos(i) * std::cos(w);
  const double a3 = std::sin(r) * std::sin(i);
  return Vec3<S>(S(a3), -a1 * cos(theta) + a2 * sin(theta), a1 * sin(theta) + a2 * cos(theta));
}

// Deformation coordinates zeta = (eta, c) of every body, with the thermal
// amplitudes c = (u_hat . body axis) / l* (Eqs. 2.17-2.18) from the body's
// orientation: the member bows along the radiation, away from the sun.
template <class S>
void bodyFrames(const Model& model, const OrbitAD& orb, const VecS<S>& q, const S& t, std::vector<Mat3<S>>& C,
                std::vector<Vec3<S>>& o, std::vector<VecS<S>>& zeta) {
  const int nb = model.bodyCount();
  C.resize(nb);
  o.resize(nb);
  zeta.resize(nb);
  const Vec3<S> radiation = attitudeMatrix(q(0), q(1), q(2)).transpose() * radiationInOrbitFrame(orb.el, orb.theta(t));
  for (int k : model.treeOrder()) {
    if (k == 0) {
      C[k] = Mat3<S>::Identity();
      o[k] = Vec3<S>::Zero();
    } else {
      const Joint& j = model.joint(k);
      const int np = model.body(j.parent).shapeCount();
      Vec3<S> s = j.attach.cast<S>(), th = Vec3<S>::Zero();
      for (int r = 0; r < np; ++r) {
        s += j.attachDisplacement().col(r).cast<S>() * zeta[j.parent](r);
        th += j.attachRotation().col(r).cast<S>() * zeta[j.parent](r);
      }
      o[k] = o[j.parent] + C[j.parent] * s;
      C[k] = C[j.parent] * rotZ(th(2)) * rotY(th(1)) * rotX(th(0)) * j.rigidOrientation.cast<S>();
      if (model.slewColumn(k) >= 0) C[k] = C[k] * rotAxis(model.spacecraft().bodies[k].slew.axis, model.slew(k).angle(t));
    }
    const BodyModel& b = model.body(k);
    zeta[k].resize(b.shapeCount());
    for (int r = 0; r < b.modeCount(); ++r) zeta[k](r) = q(model.offset(k) + r);
    const Vec3<S> local = C[k].transpose() * radiation;
    for (int r = 0; r < b.thermalCount(); ++r) zeta[k](b.modeCount() + r) = local(b.thermalAxis(r)) * (1.0 / b.thermalLength());
  }
}

// A deploying body's material (§4.5): the particles deployed at the present
// time t0 keep their distance s from the tip, x = l(t) - s, so their
// velocities are the material ones; the rest is stowed at the root.
template <class S>
void deployingNodes(const BodyModel& b, const VecS<S>& zeta, const S& t, const Vec3<S>& o, const Mat3<S>& C,
                    std::vector<Vec3<S>>& p, std::vector<double>& m) {
  const double t0 = scalarValue(t);
  const double l0 = b.deployStartLength() + b.deployProfile().angle(t0);
  const S l = b.deployProfile().angle(t) + b.deployStartLength();
  const double full = b.fullLength();
  for (std::size_t i = 0; i < b.nodeMass().size(); ++i) {
    const double s = (1.0 - b.nodePosition()[i](0) / full) * l0;  // distance from the tip
    const S x = l - s, xi = x / l;
    Vec3<S> u(x, S(b.nodePosition()[i](1)), S(0.0));
    for (std::size_t r = 0; r < b.xFunctions().size(); ++r) {
      const S shape = b.xFunctions()[r].value(xi);
      if (b.yFunctions().empty()) {  // beam: P_r along Y, Q_r along Z
        u(1) += shape * zeta(r);
        u(2) += shape * zeta(b.xFunctions().size() + r);
      } else {
        const int T = static_cast<int>(b.yFunctions().size());
        const double zetaY = b.nodePosition()[i](1) / b.width() + 0.5;
        for (int tt = 0; tt < T; ++tt) u(2) += shape * b.yFunctions()[tt](zetaY) * zeta(r * T + tt);
      }
    }
    p.push_back(o + C * u);
    m.push_back(b.nodeMass()[i] * l0 / full);
    // the stowed material, on the root line where it enters
    p.push_back(o + C * Vec3<S>(S(0.0), S(b.nodePosition()[i](1)), S(0.0)));
    m.push_back(b.nodeMass()[i] * (1.0 - l0 / full));
  }
}

// Positions of every material point in F_c relative to O_c (Eq. 2.9),
// straight from the definitions, looping over the nodes.
template <class S>
void nodePositions(const Model& model, const OrbitAD& orb, const VecS<S>& q, const S& t, std::vector<Vec3<S>>& p,
                   std::vector<double>& m, int only = -1) {
  std::vector<Mat3<S>> C;
  std::vector<Vec3<S>> o;
  std::vector<VecS<S>> zeta;
  bodyFrames(model, orb, q, t, C, o, zeta);
  p.clear();
  m.clear();
  for (int k = 0; k < model.bodyCount(); ++k) {
    if (only >= 0 && k != only) continue;
    const BodyModel& b = model.body(k);
    if (b.deploying()) {
      deployingNodes(b, zeta[k], t, o[k], C[k], p, m);
      continue;
    }
    for (std::size_t i = 0; i < b.nodeMass().size(); ++i) {
      Vec3<S> u = b.nodePosition()[i].cast<S>();
      for (int r = 0; r < b.shapeCount(); ++r) u += b.nodeShape()[i].col(r).cast<S>() * zeta[k](r);
      p.push_back(o[k] + C[k] * u);
      m.push_back(b.nodeMass()[i]);
    }
  }
}

// The material points (of body `only`, or all) at (q, q_dot, t): positions r
// in F_c relative to the system centre of mass (Eq. 2.11) or to O_c, and their
// inertial velocities omega x r + r_dot (Eqs. 2.30a, 2.33).
template <class S>
struct NodeMotion {
  std::vector<Vec3<S>> r, v;
  std::vector<double> m;
  Vec3<S> c = Vec3<S>::Zero(), cDot = Vec3<S>::Zero(), omega = Vec3<S>::Zero();  // O_c to the centre of mass, F_c's rate
};

// A modal body with a consistent mass matrix M has no material points. Its
// configuration rotated about e_a, the field e_a x u (u = rho + Phi zeta), has
// the nodal vector R_a = X_a + Σ_r zeta_r Y_{a,r} (body frame; X_a the rigid
// rotation, node translation e_a x x_i and rotation e_a; Y the body's rotated
// modes, consistent_mass.hpp): T_b^T M R_a = e_b . (e_a x ∫u dm) and
// R_a^T M R_b = ∫(e_a x u).(e_b x u) dm. Built here from the nodes and M.
template <class S>
Eigen::Matrix<S, Eigen::Dynamic, 3> rotatedConfiguration(const BodyModel& b, const VecS<S>& zeta) {
  const ModalData& fe = b.feModel();
  const int n = static_cast<int>(fe.nodes.size());
  Eigen::Matrix<S, Eigen::Dynamic, 3> R = Eigen::Matrix<S, Eigen::Dynamic, 3>::Zero(6 * n, 3);
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d arm = Eigen::Vector3d::Unit(a).cross(fe.nodes[i]);
      for (int c = 0; c < 3; ++c) R(6 * i + c, a) = S(arm(c));
      R(6 * i + 3 + a, a) = S(1.0);
    }
  for (int r = 0; r < b.modeCount(); ++r)
    for (int a = 0; a < 3; ++a) R.col(a) += b.rotatedModes().col(a + 3 * r).cast<S>() * zeta(r);
  return R;
}

// ∫u dm of a consistent-mass body from R: (∫u)_x = T_y^T M R_z, (∫u)_y = T_z^T M R_x, (∫u)_z = T_x^T M R_y.
template <class S> Vec3<S> consistentFirstMoment(const BodyModel& b, const Eigen::Matrix<S, Eigen::Dynamic, 3>& R) {
  Vec3<S> out = Vec3<S>::Zero();
  for (int a = 0; a < 3; ++a) {
    const VecS<S> MR = massTimes(b.feModel().massMatrix, VecS<S>(R.col((a + 2) % 3)));
    for (int i = 0; i < MR.size() / 6; ++i) out(a) += MR(6 * i + (a + 1) % 3);
  }
  return out;
}

// Its mass, T_a^T M T_a / 3 summed over a.
double consistentMass(const BodyModel& b) {
  const ModalData& fe = b.feModel();
  double m = 0;
  for (int a = 0; a < 3; ++a) {
    VectorXd T = VectorXd::Zero(6 * fe.nodes.size());
    for (std::size_t i = 0; i < fe.nodes.size(); ++i) T(6 * i + a) = 1.0;
    m += T.dot(massTimes(fe.massMatrix, T)) / 3.0;
  }
  return m;
}

// Kinetic energy 1/2 V^T M V (Eq. 2.33 for the FE model) and the gravity-gradient
// integral 1/2 ∫(r.r - 3 (l.r)^2) dm (Eq. 2.38) of a consistent-mass body with frame C (body
// to F_c), origin ro relative to the centre of mass (F_c), their time derivatives, and F_c's
// angular velocity omega. V = T v0 + R w + Phi zeta_dot: the nodal velocities of the origin's v0, the
// body's angular velocity w (body frame) and the deformation rates; the gravity term from the
// inertia about the centre of mass, J_ab = Z_a^T M Z_b with Z_a the nodal vector of e_a x r,
// Z_a = T C^T (e_a x ro) + R C^T e_a: ∫(r.r - 3 (l.r)^2) dm = 3 l^T J l - tr J.
template <class S>
void consistentEnergy(const BodyModel& b, const Mat3<S>& C, const Mat3<S>& Cdot, const Vec3<S>& ro,
                      const Vec3<S>& roDot, const VecS<S>& zeta, const VecS<S>& zetaDot, const Vec3<S>& omega,
                      const Vec3<S>& l, S& T, S& Ug) {
  const ModalData& fe = b.feModel();
  const int n = static_cast<int>(fe.nodes.size());
  const Eigen::Matrix<S, Eigen::Dynamic, 3> R = rotatedConfiguration(b, zeta);
  const Mat3<S> spin = Cdot * C.transpose();  // [omega_rel]x in F_c
  const Vec3<S> w = C.transpose() * (omega + Vec3<S>(spin(2, 1), spin(0, 2), spin(1, 0)));
  const Vec3<S> v0 = C.transpose() * (omega.cross(ro) + roDot);
  VecS<S> V = R * w;
  for (int i = 0; i < n; ++i) {
    V.template segment<3>(6 * i) += v0;
    for (int r = 0; r < b.modeCount(); ++r) V.template segment<6>(6 * i) += fe.shapes[i].col(r).cast<S>() * zetaDot(r);
  }
  T += 0.5 * V.dot(massTimes(fe.massMatrix, V));
  Eigen::Matrix<S, Eigen::Dynamic, 3> Z(6 * n, 3);
  for (int a = 0; a < 3; ++a) {
    const Vec3<S> e = Vec3<S>::Unit(a), arm = C.transpose() * e.cross(ro);
    Z.col(a) = R * (C.transpose() * e);
    for (int i = 0; i < n; ++i) Z.col(a).template segment<3>(6 * i) += arm;
  }
  Mat3<S> J;
  for (int a = 0; a < 3; ++a) {
    const VecS<S> MZ = massTimes(fe.massMatrix, VecS<S>(Z.col(a)));
    for (int c = 0; c < 3; ++c) J(c, a) = Z.col(c).dot(MZ);
  }
  Ug += 0.5 * (3.0 * l.dot(J * l) - J.trace());
}

template <class S>
NodeMotion<S> nodeMotion(const Model& model, const OrbitAD& orb, const VecS<S>& q, const VecS<S>& qd, const S& t,
                         bool fromCentreOfMass, int only = -1) {
  using D = Dual<S>;
  const int n = model.coordinateCount();
  VecS<D> qD(n);
  for (int i = 0; i < n; ++i) qD(i) = D(q(i), qd(i));
  std::vector<Vec3<D>> p;
  NodeMotion<S> nodes;
  nodePositions<D>(model, orb, qD, D(t, S(1.0)), p, nodes.m, only);
  Vec3<D> c = Vec3<D>::Zero();
  if (fromCentreOfMass) {
    for (std::size_t i = 0; i < p.size(); ++i) c += p[i] * D(nodes.m[i]);
    std::vector<Mat3<D>> C;
    std::vector<Vec3<D>> o;
    std::vector<VecS<D>> zeta;
    bodyFrames(model, orb, qD, D(t, S(1.0)), C, o, zeta);
    for (int k = 0; k < model.bodyCount(); ++k) {  // consistent-mass bodies: m o + C ∫u dm
      const BodyModel& b = model.body(k);
      if (!b.feModel().consistent()) continue;
      c += o[k] * D(consistentMass(b)) + C[k] * consistentFirstMoment(b, rotatedConfiguration(b, zeta[k]));
    }
    c /= D(model.totalMass());
  }
  const Vec3<S> omega = eulerRateMatrix(q(1), q(2)) * Vec3<S>(qd(0) + orb.thetaDot(orb.theta(t)), qd(1), qd(2));
  for (int a = 0; a < 3; ++a) {
    nodes.c(a) = c(a).v;
    nodes.cDot(a) = c(a).d;
  }
  nodes.omega = omega;
  for (const Vec3<D>& pi : p) {
    Vec3<S> r, rd;
    for (int a = 0; a < 3; ++a) {
      r(a) = pi(a).v - c(a).v;
      rd(a) = pi(a).d - c(a).d;
    }
    nodes.r.push_back(r);
    nodes.v.push_back(omega.cross(r) + rd);
  }
  return nodes;
}

// L = T - U (Eqs. 2.33, 2.38, 2.40) at (q, q_dot, t), summed over the nodes.
template <class S>
S lagrangian(const Model& model, const OrbitAD& orb, const VecS<S>& q, const VecS<S>& qd, const S& t) {
  const NodeMotion<S> nodes = nodeMotion(model, orb, q, qd, t, true);
  const S theta = orb.theta(t);
  const Vec3<S> l = localVertical(q(0), q(1), q(2));
  S T(0.0), Ug(0.0);
  for (std::size_t i = 0; i < nodes.m.size(); ++i) {
    T += 0.5 * nodes.m[i] * nodes.v[i].dot(nodes.v[i]);
    const S lr = l.dot(nodes.r[i]);
    Ug += 0.5 * nodes.m[i] * (nodes.r[i].dot(nodes.r[i]) - 3.0 * lr * lr);
  }
  std::vector<Mat3<S>> C;
  std::vector<Vec3<S>> o;
  std::vector<VecS<S>> zeta;
  bodyFrames(model, orb, q, t, C, o, zeta);
  for (int k = 0; k < model.bodyCount(); ++k)
    if (model.body(k).feModel().consistent()) {
      using D = Dual<S>;
      const int n = model.coordinateCount();
      VecS<D> qD(n);
      for (int i = 0; i < n; ++i) qD(i) = D(q(i), qd(i));
      std::vector<Mat3<D>> CD;
      std::vector<Vec3<D>> oD;
      std::vector<VecS<D>> zetaD;
      bodyFrames(model, orb, qD, D(t, S(1.0)), CD, oD, zetaD);
      Mat3<S> Cdot;
      Vec3<S> roDot;
      VecS<S> zetaDot(zeta[k].size());
      for (int a = 0; a < 3; ++a) {
        roDot(a) = oD[k](a).d - nodes.cDot(a);
        for (int b = 0; b < 3; ++b) Cdot(a, b) = CD[k](a, b).d;
      }
      for (int r = 0; r < zetaDot.size(); ++r) zetaDot(r) = zetaD[k](r).d;
      consistentEnergy(model.body(k), C[k], Cdot, Vec3<S>(o[k] - nodes.c), roDot, zeta[k], zetaDot, nodes.omega, l,
                       T, Ug);
    }
  S Ue(0.0);
  for (int k = 0; k < model.bodyCount(); ++k) {
    const BodyModel& b = model.body(k);
    ShapeIntegrals now = b.integrals();
    if (b.deploying()) b.integralsAt(b.deployStartLength() + b.deployProfile().angle(scalarValue(t)), now);
    for (int r = 0; r < b.shapeCount(); ++r)
      for (int s = 0; s < b.shapeCount(); ++s) Ue += 0.5 * now.K(r, s) * zeta[k](r) * zeta[k](s);
  }
  return T - orb.muOverR3(theta) * Ug - Ue;
}

// Kinetic energy of body k alone, velocities relative to O_c (deployment_model: thesis_appendage).
template <class S>
S bodyKinetic(const Model& model, const OrbitAD& orb, const VecS<S>& q, const VecS<S>& qd, const S& t, int k) {
  const NodeMotion<S> nodes = nodeMotion(model, orb, q, qd, t, false, k);
  S T(0.0);
  for (std::size_t i = 0; i < nodes.m.size(); ++i) T += 0.5 * nodes.m[i] * nodes.v[i].dot(nodes.v[i]);
  return T;
}

// The momentum flux of material entering or leaving a deploying body at its
// root, rho l_d^2 e_x (an inertia term), projected on the partial velocities
// of the root: d(F . v_root)/d qd_j with F held fixed.
VectorXd thrustForce(const Model& model, const OrbitAD& orb, int k, double t, const VectorXd& q, const VectorXd& qd) {
  using D = Dual<double>;
  using DD = Dual<D>;
  const int n = model.coordinateCount();
  const BodyModel& b = model.body(k);
  const double rate = b.deployProfile().rate(t);
  VectorXd out(n);
  for (int j = 0; j < n; ++j) {
    VecS<DD> qDD(n);
    for (int i = 0; i < n; ++i) qDD(i) = DD(D(q(i), 0.0), D(qd(i), i == j ? 1.0 : 0.0));  // eps2 on qd_j
    std::vector<Mat3<DD>> C;
    std::vector<Vec3<DD>> o;
    std::vector<VecS<DD>> zeta;
    bodyFrames(model, orb, qDD, DD(D(t, 0.0), D(1.0, 0.0)), C, o, zeta);
    const Mat3<double> E = eulerRateMatrix(q(1), q(2));
    const Vec3<double> omega = E * Vec3<double>(qd(0) + orb.thetaDot(orb.theta(t)), qd(1), qd(2));
    Vec3<double> force, position;
    for (int a = 0; a < 3; ++a) {
      force(a) = b.lineDensity() * rate * rate * C[k](a, 0).v.v;
      position(a) = o[k](a).v.v;
    }
    // d/d qd_j of (omega x o + o_dot) . force
    Vec3<double> dOmega = Vec3<double>::Zero();
    if (j < 3) dOmega = E.col(j);
    double dv = dOmega.cross(position).dot(force);
    for (int a = 0; a < 3; ++a) dv += o[k](a).d.d * force(a);
    out(j) = dv;
  }
  return out;
}

// Slow path: M = d2L/dqd2, rhs = dL/dq - d/dt|_qd(dL/dqd) + nonconservative forces.
void slowEquations(const Model& model, double t, const VectorXd& q, const VectorXd& qd, const Inputs& in,
                   MatrixXd& M, VectorXd& rhs) {
  using H = Dual<Dual<double>>;
  const int n = model.coordinateCount();
  const OrbitAD orb{model.orbit(), model.spacecraft().orbit};
  auto lift = [&](const VectorXd& x) {
    VecS<H> y(n);
    for (int i = 0; i < n; ++i) y(i) = H(x(i));
    return y;
  };
  M.resize(n, n);
  rhs.resize(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j) {
      VecS<H> qdH = lift(qd);
      qdH(i).v.d += 1.0;  // eps1 on qd_i
      qdH(j).d.v += 1.0;  // eps2 on qd_j
      M(i, j) = M(j, i) = lagrangian<H>(model, orb, lift(q), qdH, H(t)).d.d;
    }
  for (int i = 0; i < n; ++i) {
    VecS<H> qH = lift(q), qdH = lift(qd);
    qdH(i).v.d = 1.0;                                   // eps1: d/dqd_i
    for (int j = 0; j < n; ++j) qH(j).d.v = qd(j);      // eps2: along (qd, 1) in (q, t)
    const H tH(Dual<double>(t, 0.0), Dual<double>(1.0, 0.0));
    const double ddtMomentum = lagrangian<H>(model, orb, qH, qdH, tH).d.d;
    VecS<H> qG = lift(q);
    qG(i).v.d = 1.0;
    const double dLdq = lagrangian<H>(model, orb, qG, lift(qd), H(t)).v.d;
    rhs(i) = dLdq - ddtMomentum;
  }
  const Mat3<double> E = eulerRateMatrix(q(1), q(2));
  rhs.head<3>() += in.generalizedTorque + E.transpose() * in.bodyTorque;
  for (int k = 0; k < model.bodyCount(); ++k) {
    const BodyModel& b = model.body(k);
    const int nk = b.modeCount();
    ShapeIntegrals now = b.integrals();
    if (b.deploying()) b.integralsAt(b.deployStartLength() + b.deployProfile().angle(t), now);
    if (nk) rhs.segment(model.offset(k), nk) -= now.C * qd.segment(model.offset(k), nk);
    if (b.deploying()) rhs -= thrustForce(model, orb, k, t, q, qd);
  }
  using Scope = Spacecraft::MassRateScope;
  if (model.spacecraft().thesisMassRate && model.spacecraft().massRateScope != Scope::System) {
    for (int k : model.deployBodies()) {  // per deploying body, m'/m = l_dot / l
      const BodyModel& b = model.body(k);
      const double ratio = b.deployProfile().rate(t) / (b.deployStartLength() + b.deployProfile().angle(t));
      const bool own = model.spacecraft().massRateScope == Scope::Appendage;
      for (int i = 0; i < n; ++i) {
        if (!own && (i < model.offset(k) || i >= model.offset(k) + b.modeCount())) continue;
        VecS<H> qdH = lift(qd);
        qdH(i).v.d = 1.0;
        rhs(i) -= ratio * (own ? bodyKinetic<H>(model, orb, lift(q), qdH, H(t), k).v.d
                               : lagrangian<H>(model, orb, lift(q), qdH, H(t)).v.d);
      }
    }
  } else if (model.spacecraft().thesisMassRate) {  // Eq. (4.6): (m'/m) dL/dq_dot, the thesis's term
    double mass = 0, rate = 0;
    for (int k : model.deployBodies()) {
      const BodyModel& b = model.body(k);
      mass += b.lineDensity() * (b.deployStartLength() + b.deployProfile().angle(t));
      rate += b.lineDensity() * b.deployProfile().rate(t);
    }
    for (int i = 0; i < n; ++i) {
      VecS<H> qdH = lift(qd);
      qdH(i).v.d = 1.0;
      rhs(i) -= rate / mass * lagrangian<H>(model, orb, lift(q), qdH, H(t)).v.d;
    }
  }
}

// A random but physically sized state: attitude and large deformations.
void randomState(const Model& model, std::mt19937& rng, VectorXd& q, VectorXd& qd, Inputs& in, double& t) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = model.coordinateCount();
  q.resize(n);
  qd.resize(n);
  const double rate = model.orbit().meanMotion();
  for (int i = 0; i < 3; ++i) {
    q(i) = 0.6 * u(rng);
    qd(i) = 2.0 * rate * u(rng);
  }
  for (int k = 0; k < model.bodyCount(); ++k) {
    const BodySpec& b = model.spacecraft().bodies[k];
    const BodyModel& bm = model.body(k);
    for (int r = 0; r < bm.modeCount(); ++r) {
      const double w = bm.modalFrequency(r);
      q(model.offset(k) + r) = 0.05 * b.length * u(rng);
      qd(model.offset(k) + r) = 0.05 * b.length * w * u(rng);
    }
  }
  for (int i = 0; i < 3; ++i) {
    in.generalizedTorque(i) = u(rng);
    in.bodyTorque(i) = u(rng);
  }
  t = model.spacecraft().orbit.period * 0.5 * (1.0 + u(rng));
}

// A quaternion model's Euler twin: the same spacecraft in pitch, roll, yaw,
// for the slow Lagrangian path, which differentiates Euler angles.
Spacecraft eulerTwin(const Model& model) {
  Spacecraft sc = model.spacecraft();
  sc.attitudeCoordinates = Spacecraft::Attitude::Euler;
  return sc;
}

// A random state x = (configuration, speeds) of the model and inputs: the
// Euler twin's random state, and for a quaternion model its quaternion
// (deliberately not of unit norm: the equations must not see the norm) and
// omega = E(roll, yaw) alpha_dot. Returns the twin's (q, q_dot) too.
void randomStateOf(const Model& model, const Model& euler, std::mt19937& rng, VectorXd& x, VectorXd& q, VectorXd& qd,
                   Inputs& in, double& t) {
  randomState(euler, rng, q, qd, in, t);
  const int n = model.coordinateCount(), nq = model.configurationCount();
  x.resize(nq + n);
  if (!model.quaternion()) {
    x << q, qd;
    return;
  }
  std::uniform_real_distribution<double> scale(0.8, 1.25);
  x.head<4>() = scale(rng) * matrixQuaternion(attitudeMatrix(q(0), q(1), q(2)));
  x.segment(4, n - 3) = q.tail(n - 3);
  x.segment<3>(nq) = eulerRateMatrix(q(1), q(2)) * qd.head<3>();
  x.tail(n - 3) = qd.tail(n - 3);
}

// The slow equations of the model in its own speeds. For a quaternion model,
// Kane's equations in u = W q_dot with W = diag(E, 1) from the Euler twin's
// Lagrange equations M_e q_dd = rhs_e: q_dd = W^-1 u_d - W^-1 W_d q_dot, so
//   M_u = W^-T M_e W^-1,  rhs_u = W^-T (rhs_e + M_e W^-1 W_d q_dot)
// (only the attitude block of W moves: E_d alpha_dot), and the twin's
// generalized torques are E^T times the quaternion model's.
void slowSpeedEquations(const Model& model, const Model& euler, double t, const VectorXd& q, const VectorXd& qd,
                        const Inputs& in, MatrixXd& M, VectorXd& rhs) {
  if (!model.quaternion()) return slowEquations(model, t, q, qd, in, M, rhs);
  const int n = model.coordinateCount();
  const Mat3<double> E = eulerRateMatrix(q(1), q(2)), Einv = E.inverse();
  Inputs twin = in;
  twin.generalizedTorque = E.transpose() * in.generalizedTorque;
  MatrixXd Me;
  VectorXd rhsE;
  slowEquations(euler, t, q, qd, twin, Me, rhsE);
  MatrixXd Winv = MatrixXd::Identity(n, n);
  Winv.topLeftCorner<3, 3>() = Einv;
  VectorXd bias = VectorXd::Zero(n);
  bias.head<3>() = Einv * (eulerRateMatrixDot(q(1), q(2), qd(1), qd(2)) * qd.head<3>());
  M = Winv.transpose() * Me * Winv;
  rhs = Winv.transpose() * (rhsE + Me * bias);
}

int lagrangianCheck(const Model& model, int samples) {
  std::mt19937 rng(20261212);
  Data data(model);
  const Model euler(eulerTwin(model));
  const int n = model.coordinateCount(), nq = model.configurationCount();
  for (int sample = 0; sample < samples; ++sample) {
    VectorXd x, q, qd, rhsSlow;
    MatrixXd Mslow;
    Inputs in;
    double t;
    randomStateOf(model, euler, rng, x, q, qd, in, t);
    const bool ok = evaluate(model, data, t, x.head(nq), x.tail(n), in);
    slowSpeedEquations(model, euler, t, q, qd, in, Mslow, rhsSlow);
    // Dimensionless comparison: M_ij / sqrt(M_ii M_jj) and rhs_i / sqrt(M_ii).
    const VectorXd scale = Mslow.diagonal().cwiseSqrt().cwiseInverse();
    const MatrixXd massQ = data.massExt.topLeftCorner(n, n);
    const MatrixXd dM = scale.asDiagonal() * (massQ - Mslow) * scale.asDiagonal();
    const VectorXd rs = scale.asDiagonal() * rhsSlow, rf = scale.asDiagonal() * data.rhs;
    const double massError = dM.cwiseAbs().maxCoeff();
    const double forceError = (rf - rs).cwiseAbs().maxCoeff() / rs.cwiseAbs().maxCoeff();
    const double asym = (massQ - massQ.transpose()).cwiseAbs().maxCoeff() / massQ.cwiseAbs().maxCoeff();
    // The accelerations (the fast path's solver, tree_solver.hpp) against a dense Cholesky solve of the slow
    // path's equations, as sqrt(M_ii) qdd_i relative to the largest.
    const VectorXd accelSlow = Mslow.llt().solve(rhsSlow).cwiseQuotient(scale), accel = data.qdd.cwiseQuotient(scale);
    const double accelerationError = (accel - accelSlow).cwiseAbs().maxCoeff() / accelSlow.cwiseAbs().maxCoeff();
    const MatrixXd scaled = scale.asDiagonal() * massQ * scale.asDiagonal();
    const double minEig = Eigen::SelfAdjointEigenSolver<MatrixXd>(scaled).eigenvalues().minCoeff();
    std::printf("{\"sample\": %d, \"ok\": %s, \"mass_error\": %.3e, \"force_error\": %.3e, \"asymmetry\": %.3e, "
                "\"acceleration_error\": %.3e, \"tree_factorization\": %s, \"min_scaled_eigenvalue\": %.6e}\n",
                sample, ok ? "true" : "false", massError, forceError, asym, accelerationError,
                data.solver.usesTree() ? "true" : "false", minEig);
  }
  return 0;
}

// Every body's shape integrals, to compare the consistent-mass and material-point formations.
int integralsDump(const Model& model) {
  auto list = [](const auto& m) {
    std::string out = "[";
    for (Eigen::Index i = 0; i < m.size(); ++i) {
      char number[32];
      std::snprintf(number, sizeof number, "%s%.17g", i ? ", " : "", m.data()[i]);
      out += number;
    }
    return out + "]";
  };
  for (int k = 0; k < model.bodyCount(); ++k) {
    const ShapeIntegrals& I = model.body(k).integrals();
    std::string P0 = "[", Q = "[";
    for (std::size_t r = 0; r < I.P0.size(); ++r) P0 += (r ? ", " : "") + list(I.P0[r]);
    for (std::size_t c = 0; c < I.Q.size(); ++c) Q += (c ? ", " : "") + list(I.Q[c]);
    std::printf("{\"body\": \"%s\", \"mass\": %.17g, \"S0\": %s, \"N0\": %s, \"S1\": %s, \"P0\": %s], \"Q\": %s], "
                "\"modal_mass\": %s, \"K\": %s}\n",
                model.spacecraft().bodies[k].name.c_str(), I.mass, list(I.S0).c_str(), list(I.N0).c_str(),
                list(I.S1).c_str(), P0.c_str(), Q.c_str(), list(I.modalMass).c_str(), list(I.K).c_str());
  }
  return 0;
}

int allocationCheck(const Model& model) {
  std::mt19937 rng(7);
  Data data(model);
  const Model euler(eulerTwin(model));
  const int n = model.coordinateCount(), nq = model.configurationCount();
  VectorXd x, q, qd;
  Inputs in;
  double t;
  randomStateOf(model, euler, rng, x, q, qd, in, t);
  evaluate(model, data, t, x.head(nq), x.tail(n), in);
  const long before = gAllocations.load();
  for (int i = 0; i < 100; ++i) evaluate(model, data, t + i, x.head(nq), x.tail(n), in);
  std::printf("{\"allocations_per_evaluation\": %.3f}\n", (gAllocations.load() - before) / 100.0);
  return 0;
}

int benchmark(const Model& model, int reps) {
  std::mt19937 rng(11);
  Data data(model);
  const Model euler(eulerTwin(model));
  const int n = model.coordinateCount(), nq = model.configurationCount();
  VectorXd x, q, qd;
  Inputs in;
  double t;
  randomStateOf(model, euler, rng, x, q, qd, in, t);
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < reps; ++i) evaluate(model, data, t + 1e-3 * i, x.head(nq), x.tail(n), in);
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / reps;
  std::printf("{\"coordinates\": %d, \"microseconds_per_evaluation\": %.3f}\n", model.coordinateCount(), us);
  return 0;
}

// The state derivatives and every output at (t, x, u), in the order of
// TangentModel's stateDerivative() then `outputs`.
VectorXd plantFunction(const Model& model, Data& data, const std::vector<const Variable*>& outputs, double t,
                       const VectorXd& x, const Inputs& in) {
  const int n = model.coordinateCount(), nx = static_cast<int>(x.size());
  if (!evaluate(model, data, t, x.head(nx - n), x.tail(n), in)) throw std::runtime_error("evaluation failed");
  reducedDynamics(model, data);
  outputQuantities(model, data);
  VectorXd y(nx + outputs.size());
  y << data.configurationRate, data.qdd, VectorXd::Zero(outputs.size());
  for (std::size_t i = 0; i < outputs.size(); ++i) y(nx + i) = outputValue(model, data, *outputs[i]);
  return y;
}

// Unit direction j of (x, u): a state for j < nx, else an input.
void unitDirection(int nx, int j, double size, VectorXd& dx, Inputs& du) {
  dx.setZero(nx);
  du = Inputs{};
  if (j < nx) dx(j) = size;
  else if (j < nx + 3) du.generalizedTorque(j - nx) = size;
  else du.bodyTorque(j - nx - 3) = size;
}

// Exact directional derivatives along every state and input against
// Richardson-extrapolated central differences (steps h and h/2, error
// O(h^4)) with h = 1e-3 of the state's size (its value, at least its
// nominal; inputs 1e-3 N m): truncation ~1e-12, rounding ~1e-13 |f_i| / r_i.
// Errors per entry are |AD - FD| h_j / r_i, r_i the largest change |J_ij| h_j
// of row i over all directions (the row's scale), but at least 1e-7 F_i and
// 1e-15 (SI), F_i the largest |f| of the row's quantity (all components of
// M~, of the inertia, ...): below that a change is rounding (the
// differences' own is about 1e-16 F_i; a derivative that is zero by symmetry
// comes out of AD as a residue like 1e-23). Rows that AD finds identically
// zero report the largest finite-difference change instead, relative to
// max(F_i, 1). The AD derivatives with respect to the
// generalized torques are M^-1 e_i: checked against the mass matrix of the
// differentiated Lagrangian (slowEquations).
int jacobianCheck(const Model& model, int samples) {
  std::mt19937 rng(20261213);
  const VariableTable table(model);
  const int n = model.coordinateCount(), nx = model.configurationCount() + n, nk = nx + 6;
  const Model euler(eulerTwin(model));
  std::vector<const Variable*> outputs;
  VectorXd nominal = VectorXd::Ones(nk);
  std::vector<std::string> rowName(nx), colName(nk);
  std::vector<int> quantity(nx);  // rows of one quantity: state derivatives each alone, outputs by kind and body
  for (int i = 0; i < nx; ++i) quantity[i] = -1 - i;
  for (const Variable& v : table.all()) {
    if (v.binding == Binding::Output) outputs.push_back(&v);
    if (v.binding == Binding::State) {
      nominal(v.index) = v.nominal;
      colName[v.index] = v.name;
    }
    if (v.binding == Binding::Input) colName[nx + v.index] = v.name;
    if (v.binding == Binding::Derivative) rowName[v.index] = v.name;
  }
  for (const Variable* v : outputs) {
    rowName.push_back(v->name);
    quantity.push_back(static_cast<int>(v->output) * model.bodyCount() + v->index);
  }
  const int m = nx + static_cast<int>(outputs.size());
  Data data(model);
  TangentModel tangent(model);
  for (int sample = 0; sample < samples; ++sample) {
    VectorXd x, q, qd, dx;
    Inputs in, du;
    double t;
    randomStateOf(model, euler, rng, x, q, qd, in, t);
    MatrixXd ad(m, nk), fd(m, nk);
    const VectorXd f0 = plantFunction(model, data, outputs, t, x, in);
    VectorXd magnitude = VectorXd::Zero(m);  // F_i
    for (int i = 0; i < m; ++i)
      for (int k = 0; k < m; ++k)
        if (quantity[k] == quantity[i]) magnitude(i) = std::max(magnitude(i), std::abs(f0(k)));
    bool ok = true;
    for (int j = 0; j < nk; ++j) {
      const double h = 1e-3 * std::max(nominal(j), j < nx ? std::abs(x(j)) : 1.0);
      unitDirection(nx, j, 1.0, dx, du);
      ok = tangent.directional(model, t, x, in, dx, du) && ok;
      ad.col(j).head(nx) = tangent.stateDerivative();
      for (std::size_t i = 0; i < outputs.size(); ++i) ad(nx + i, j) = tangent.output(model, *outputs[i]);
      auto centralDifference = [&](double step) {
        unitDirection(nx, j, step, dx, du);
        Inputs plus = in, minus = in;
        plus.generalizedTorque += du.generalizedTorque;
        plus.bodyTorque += du.bodyTorque;
        minus.generalizedTorque -= du.generalizedTorque;
        minus.bodyTorque -= du.bodyTorque;
        return VectorXd((plantFunction(model, data, outputs, t, x + dx, plus) -
                         plantFunction(model, data, outputs, t, x - dx, minus)) / (2 * step));
      };
      fd.col(j) = (4.0 * centralDifference(0.5 * h) - centralDifference(h)) / 3.0;
      ad.col(j) *= h;  // both as changes over the step
      fd.col(j) *= h;
    }
    double maxError = 0, zeroRowChange = 0;
    int wi = 0, wj = 0, zeroRows = 0;
    for (int i = 0; i < m; ++i) {
      const double rowChange = ad.row(i).cwiseAbs().maxCoeff();
      const double rowScale = std::max({rowChange, 1e-7 * magnitude(i), 1e-15});
      if (rowChange == 0) {
        ++zeroRows;
        zeroRowChange = std::max(zeroRowChange, fd.row(i).cwiseAbs().maxCoeff() / std::max(magnitude(i), 1.0));
        continue;
      }
      for (int j = 0; j < nk; ++j) {
        const double e = std::abs(ad(i, j) - fd(i, j)) / rowScale;
        if (e > maxError) {
          maxError = e;
          wi = i;
          wj = j;
        }
      }
    }
    // M (d q_dd / d Q_i) = e_i with the Lagrangian's M.
    MatrixXd Mslow;
    VectorXd rhsSlow;
    slowSpeedEquations(model, euler, t, q, qd, in, Mslow, rhsSlow);
    double inputError = 0;
    for (int i = 0; i < 3; ++i) {
      unitDirection(nx, nx + i, 1.0, dx, du);
      tangent.directional(model, t, x, in, dx, du);
      const VectorXd residual = Mslow * tangent.stateDerivative().tail(n) - VectorXd::Unit(n, i);
      inputError = std::max(inputError, residual.cwiseAbs().maxCoeff());
    }
    std::printf("{\"sample\": %d, \"ok\": %s, \"directions\": %d, \"unknowns\": %d, \"max_error\": %.3e, "
                "\"worst_unknown\": \"%s\", \"worst_known\": \"%s\", \"zero_rows\": %d, \"zero_row_change\": %.3e, "
                "\"input_error\": %.3e}\n",
                sample, ok ? "true" : "false", nk, m, maxError, rowName[wi].c_str(), colName[wj].c_str(), zeroRows,
                zeroRowChange, inputError);
  }
  return 0;
}

// Microseconds and heap allocations per directional derivative (all states and outputs).
int tangentBenchmark(const Model& model) {
  std::mt19937 rng(11);
  const VariableTable table(model);
  TangentModel tangent(model);
  const int n = model.coordinateCount(), nx = model.configurationCount() + n;
  const Model euler(eulerTwin(model));
  VectorXd x, q, qd, dx;
  Inputs in, du;
  double t;
  randomStateOf(model, euler, rng, x, q, qd, in, t);
  unitDirection(nx, 1, 1.0, dx, du);
  tangent.directional(model, t, x, in, dx, du);
  const int reps = 5000;
  const long before = gAllocations.load();
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < reps; ++i) {
    unitDirection(nx, i % (nx + 6), 1.0, dx, du);
    tangent.directional(model, t + 1e-3 * i, x, in, dx, du);
  }
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / reps;
  const long allocations = gAllocations.load() - before;
  double sink = 0;
  const long beforeOutputs = gAllocations.load();
  for (const Variable& v : table.all())
    if (v.binding == Binding::Output) sink += tangent.output(model, v);
  std::printf("{\"coordinates\": %d, \"microseconds_per_direction\": %.3f, \"allocations_per_direction\": %.3f, "
              "\"allocations_all_outputs\": %ld, \"sink\": %g}\n",
              n, us, static_cast<double>(allocations) / reps, gAllocations.load() - beforeOutputs, sink);
  return 0;
}

// The environment's load per unit area (plate), length (beam) or on a facet
// (rigid, area included), body frame, written out per element from the
// flat-element and cylinder formulas of environment.hpp.
Eigen::Vector3d elementLoad(const SurfaceSpec& f, BodyKind kind, const Eigen::Vector3d& s, const Eigen::Vector3d& w,
                            const Eigen::Vector3d& normal, double area, const EnvironmentState& env) {
  const double q = 0.5 * env.density * f.dragCoefficient;
  Eigen::Vector3d F = Eigen::Vector3d::Zero();
  if (kind == BodyKind::Beam) {
    const Eigen::Vector3d a = Eigen::Vector3d::UnitX(), sn = s - s.dot(a) * a;
    const double sinG = sn.norm();
    F -= env.pressure * f.diameter *
         ((f.absorbed + f.diffuse) * sinG * s + 4.0 / 3.0 * f.specular * sinG * sn + M_PI / 6.0 * f.diffuse * sn);
    F -= q * f.diameter * w.cross(a).norm() * w;
    return F;
  }
  Eigen::Vector3d n = normal;
  if (kind == BodyKind::Plate && n.dot(s) < 0) n = -n;  // the lit face
  const double c = n.dot(s);
  if (c > 0) F -= env.pressure * area * c * ((1 - f.specular) * s + 2 * (f.specular * c + f.diffuse / 3) * n);
  const double windward = kind == BodyKind::Plate ? std::abs(normal.dot(w)) : normal.dot(w);
  if (windward > 0) F -= q * area * windward * w;
  return F;
}

// The environment's generalized forces of the fast assembly (the right-hand
// side with the environment less the one without) against the virtual work
// of the distributed load: each material point of a plate or beam carries
// its share (its mass times the area or length per unit mass) of the load,
// each facet its own, Q_j = Σ F_i . d(v_i - v_cm)/d(q_dot_j) by central
// differences in q_dot (exact: v is linear in q_dot); and the torque
// outputs against Σ (r_i - r_cm) x F_i.
int loadsCheck(const Model& model, int samples) {
  std::mt19937 rng(20261214);
  Spacecraft quiet = model.spacecraft();
  quiet.environment.solarPressure = quiet.environment.drag = false;
  const Model without(quiet);
  Data data(model), bare(without);
  const int n = model.coordinateCount();
  const OrbitAD orb{model.orbit(), model.spacecraft().orbit};
  for (int sample = 0; sample < samples; ++sample) {
    VectorXd q, qd;
    Inputs in;
    double t;
    randomState(model, rng, q, qd, in, t);
    evaluate(model, data, t, q, qd, in);
    evaluate(without, bare, t, q, qd, in);
    const VectorXd fast = data.rhs - bare.rhs;
    const EnvironmentState& env = data.environment;
    std::vector<Mat3<double>> C;
    std::vector<Vec3<double>> o;
    std::vector<VecS<double>> zeta;
    bodyFrames(model, orb, q, t, C, o, zeta);
    const Eigen::Vector3d wind = data.attitudeMatrix.transpose() * env.wind;  // F_c
    // loads (F_c) at material points and facets: body k, index of the node (or -1), facet position
    struct Point { int body, node; Eigen::Vector3d local, force; };
    std::vector<Point> points;
    int first = 0;
    std::vector<int> firstNode(model.bodyCount());
    for (int k = 0; k < model.bodyCount(); ++k) {
      const BodyModel& bm = model.body(k);
      const BodySpec& spec = model.spacecraft().bodies[k];
      firstNode[k] = first;
      first += static_cast<int>(bm.nodeMass().size());
      if (!spec.surface.active) continue;
      const Eigen::Vector3d s = C[k].transpose() * data.sun, w = C[k].transpose() * wind;
      if (spec.kind == BodyKind::Rigid) {
        for (const SurfaceSpec::Facet& f : spec.surface.facets)
          points.push_back({k, -1, f.position, C[k] * elementLoad(spec.surface, spec.kind, s, w, f.normal, f.area, env)});
        continue;
      }
      const double perMass = (spec.kind == BodyKind::Plate ? bm.width() : 1.0) / bm.lineDensity();
      const Eigen::Vector3d load = elementLoad(spec.surface, spec.kind, s, w, Eigen::Vector3d::UnitZ(), 1.0, env);
      for (std::size_t i = 0; i < bm.nodeMass().size(); ++i)
        points.push_back({k, firstNode[k] + static_cast<int>(i), Eigen::Vector3d::Zero(),
                          C[k] * (bm.nodeMass()[i] * perMass * load)});
    }
    // Power of the loads on the motion relative to C^f at speeds qd.
    auto power = [&](const VectorXd& rates, Eigen::Vector3d* torque) {
      const NodeMotion<double> nodes = nodeMotion(model, orb, q, rates, t, false);
      Eigen::Vector3d vcm = Eigen::Vector3d::Zero(), rcm = Eigen::Vector3d::Zero();
      for (std::size_t i = 0; i < nodes.m.size(); ++i) {
        vcm += nodes.m[i] * nodes.v[i];
        rcm += nodes.m[i] * nodes.r[i];
      }
      vcm /= model.totalMass();
      rcm /= model.totalMass();
      using D = Dual<double>;
      VecS<D> qD(n);
      for (int i = 0; i < n; ++i) qD(i) = D(q(i), rates(i));
      std::vector<Mat3<D>> CD;
      std::vector<Vec3<D>> oD;
      std::vector<VecS<D>> zD;
      bodyFrames(model, orb, qD, D(t, 1.0), CD, oD, zD);
      const Vec3<double> omega = eulerRateMatrix(q(1), q(2)) * Vec3<double>(rates(0) + orb.thetaDot(orb.theta(t)), rates(1), rates(2));
      double P = 0;
      if (torque) torque->setZero();
      for (const Point& p : points) {
        Eigen::Vector3d r, v;
        if (p.node >= 0) {
          r = nodes.r[p.node];
          v = nodes.v[p.node];
        } else {
          const Vec3<D> x = oD[p.body] + CD[p.body] * p.local.cast<D>();
          for (int a = 0; a < 3; ++a) {
            r(a) = x(a).v;
            v(a) = x(a).d;
          }
          v += omega.cross(r);
        }
        P += p.force.dot(v - vcm);
        if (torque) *torque += (r - rcm).cross(p.force);
      }
      return P;
    };
    VectorXd slow(n);
    const double h = 1e-3;
    for (int j = 0; j < n; ++j) {
      VectorXd plus = qd, minus = qd;
      plus(j) += h;
      minus(j) -= h;
      slow(j) = (power(plus, nullptr) - power(minus, nullptr)) / (2 * h);
    }
    Eigen::Vector3d torque;
    power(qd, &torque);
    const Eigen::Vector3d fastTorque = data.solarTorque + data.dragTorque;
    const double scale = slow.cwiseAbs().maxCoeff();
    std::printf("{\"sample\": %d, \"eclipse\": %s, \"force_error\": %.3e, \"largest\": %.6e, \"torque_error\": %.3e, "
                "\"torque\": %.6e}\n",
                sample, env.eclipse ? "true" : "false", (fast - slow).cwiseAbs().maxCoeff() / scale, scale,
                (fastTorque - torque).norm() / torque.norm(), torque.norm());
  }
  return 0;
}

// Angle, rate and acceleration of a table slew at the given times.
int slewCheck(int argc, char** argv) {
  SlewSpec spec;
  spec.active = spec.table = true;
  for (int i = 2; i + 1 < argc && std::string(argv[i]) != "at"; i += 2) {
    spec.times.push_back(std::atof(argv[i]));
    spec.angles.push_back(std::atof(argv[i + 1]));
  }
  const SlewProfile profile(spec);
  int i = 2;
  while (std::string(argv[i]) != "at") ++i;
  for (++i; i < argc; ++i) {
    const double t = std::atof(argv[i]);
    std::printf("{\"t\": %.17g, \"angle\": %.17g, \"rate\": %.17g, \"acceleration\": %.17g}\n", t, profile.angle(t),
                profile.rate(t), profile.acceleration(t));
  }
  return 0;
}

int modesCheck() {
  std::printf("[\n");
  for (int r = 1; r <= 8; ++r) {
    const BeamFunction c = BeamFunction::cantilever(r), f = BeamFunction::freeFree(r);
    std::printf("{\"mode\": %d, \"cantilever_beta\": %.12f, \"cantilever\": [%.3e, %.3e, %.3e, %.3e, %.15f], "
                "\"free_free_beta\": %.12f, \"free_free\": [%.3e, %.3e, %.3e, %.3e, %.15f]}%s\n",
                r, c.beta(), c(0, 0), c(0, 1), c(1, 2), c(1, 3), c(1, 0), f.beta(), f(0, 2), f(0, 3), f(1, 2), f(1, 3),
                f(1, 0), r < 8 ? "," : "");
  }
  std::printf("]\n");
  return 0;
}

}  // namespace orbiflex::check

int main(int argc, char** argv) {
  using namespace orbiflex;
  try {
    const std::string what = argc > 1 ? argv[1] : "";
    if (what == "modes") return check::modesCheck();
    if (what == "slew") return check::slewCheck(argc, argv);
    if (argc < 3) {
      std::fprintf(stderr, "usage: orbiflex-check lagrangian|allocations|bench|jacobian|tangent-bench|loads|integrals CONFIG.json [SAMPLES] | modes\n");
      return 2;
    }
    const Model model(readSpacecraft(argv[2]));
    if (what == "lagrangian") return check::lagrangianCheck(model, argc > 3 ? std::atoi(argv[3]) : 3);
    if (what == "allocations") return check::allocationCheck(model);
    if (what == "bench") return check::benchmark(model, argc > 3 ? std::atoi(argv[3]) : 20000);
    if (what == "jacobian") return check::jacobianCheck(model, argc > 3 ? std::atoi(argv[3]) : 2);
    if (what == "tangent-bench") return check::tangentBenchmark(model);
    if (what == "loads") return check::loadsCheck(model, argc > 3 ? std::atoi(argv[3]) : 3);
    if (what == "integrals") return check::integralsDump(model);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 2;
}
