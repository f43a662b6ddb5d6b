// Equations of motion M(q,t) q_dd = Q - b(q, q_d, t) of the whole tree
// (thesis Eq. 2.43), assembled by Kane's method from body-level shape
// integrals (DESIGN §4): no loop over material points, no allocation.
#pragma once
#include <Eigen/Dense>
#include <limits>
#include <vector>

#include "dual.hpp"
#include "environment.hpp"
#include "model.hpp"
#include "positive_solver.hpp"
#include "tree_solver.hpp"

namespace orbiflex {

// The equations of motion are written once for a scalar S: double, or the
// dual number that carries a directional derivative along the states and
// inputs (linearization.hpp). Time and what depends on it alone (orbit,
// prescribed motion, deployed lengths and their shape integrals) stay double.
template <class S> using VectorX = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <class S> using MatrixX = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
using DualNumber = Dual<double>;

// The root's columns, the first of every body's (Model::activeColumns): pitch, roll, yaw and theta.
constexpr int kRootColumns = 4;

// Inputs of the FMU: generalized torques on (pitch, roll, yaw) and a
// body-frame torque on B_c, both N m.
template <class S> struct InputsT {
  Eigen::Matrix<S, 3, 1> generalizedTorque = Eigen::Matrix<S, 3, 1>::Zero();
  Eigen::Matrix<S, 3, 1> bodyTorque = Eigen::Matrix<S, 3, 1>::Zero();
};
using Inputs = InputsT<double>;

// Per-body kinematic workspace (F_c components unless "local"). The body's
// deformation coordinates zeta = (eta, c): modal states and thermal amplitudes.
// (T: the scalar; S is the first shape integral.)
template <class T> struct BodyStateT {
  using Vector3 = Eigen::Matrix<T, 3, 1>;
  using Matrix3 = Eigen::Matrix<T, 3, 3>;
  Matrix3 C;                // body frame -> F_c
  Vector3 o;                // frame origin relative to O_c
  Vector3 W;                // local: inertial angular velocity (the origin's velocity is not needed: the
                            // kinetic terms come from the partial velocities JL and the accelerations below)
  Vector3 A0, alpha0;       // local: their accelerations with q_dd = theta_dd = 0
  Vector3 S;                // local ∫ u dm, u = rho + Phi eta
  Matrix3 N;                // local ∫ u u^T dm
  std::vector<Matrix3> P;   // local ∫ Phi_r u^T dm
  VectorX<T> zeta, zetaDot, zetaAcc0;  // deformation, its rate, its acceleration with q_dd = 0
  ShapeIntegrals integrals;  // current shape integrals of a deploying body
  double length = 0, lengthRate = 0;  // current length of a deploying body and its rate
  Vector3 sun;              // local direction cosines of the sun (Eq. 2.8), if Model::facesSun
  // Partial velocities are stored on the na columns of Model::activeColumns
  // of the body (the others are zero); with Model::rootFromMoments, only on its
  // own columns and on those its parent owns (on the columns its parent inherits
  // the body and its descendants move as one rigid body: subtreeCouplings in
  // dynamics.cpp), and on the root columns only B_c's.
  MatrixX<T> JL;            // (6+nz) x na: local partial velocities (V, Omega, zeta_dot)
  int inheritedColumns = 0;  // the first of Model::activeColumns, its parent's (B_c: the root columns)
  Eigen::Matrix<T, 3, Eigen::Dynamic> jointRotation;  // G Theta_p(a) of the joint, parent frame: 3 x n_p
  MatrixX<T> Mk, MJ;        // body mass matrix (local), its columns over zeta alone (body_forces.cpp), and Mk * JL
  MatrixX<T> MJJ;           // JL^T Mk JL: its upper triangle (MJ, MJJ: not what Mk holds, projectedMass)
  std::vector<int> massIndex;  // where MJJ's upper triangle (column by column) adds in massExt's upper triangle
  VectorX<T> JF;            // JL^T force
  VectorX<T> force;         // (6+n_k): gravity-gradient force minus velocity-dependent inertia force
  T elasticEnergy = 0;      // Eq. (2.40) of the body
  // The body and its descendants (F_c, about O_c; the body's own, ownSums, until subtreeCouplings adds
  // theirs; without Model::rootFromMoments only outputQuantities forms them, the body's own):
  double subtreeMass = 0;
  Vector3 first;            // Σ ∫ r dm
  Matrix3 moments;          // Σ ∫ r r^T dm
  Vector3 resultant, torque;  // of their generalized forces (the rows V, Omega of force), the torque about O_c
  std::vector<int> subtreeColumns;  // the columns they own (the bodies' own columns of Model::activeColumns)
  std::vector<int> couplingIndex;  // where subtreeCouplings adds their couplings with the parent's own columns
  MatrixX<T> parentTwists;  // 6 x (the parent's own columns): the rigid motion (v at O_c, omega; F_c) on each
};
using BodyState = BodyStateT<double>;

// Per-instance workspace (DESIGN §2: the Data of Model/Data). Sized once.
template <class S> struct DataT {
  using Scalar = S;
  using Vector = VectorX<S>;
  using Vector3 = Eigen::Matrix<S, 3, 1>;
  using Matrix3 = Eigen::Matrix<S, 3, 3>;
  explicit DataT(const Model& model);

  std::vector<BodyStateT<S>> body;
  // Over the extended coordinates (q, theta, slew angles), P = prescribedCount():
  MatrixX<S> massExt;         // (n+P)^2 mass matrix, centre-of-mass corrected
  MatrixX<S> modalMass;       // what massExt starts from: ∫ Phi^T Phi dm on every body's modal columns
                              // (upper triangle; constant: none of a deploying body's)
  Eigen::Matrix<S, 3, Eigen::Dynamic> momentum;  // 3 x (n+P): Σ ∫ partial velocities dm = M ∂v_cm/∂q_d
  // If Model::rootFromMoments, 3 x (n+P): Σ ∫ r x partial velocities dm about O_c, F_c, the moments of
  // momentum, on all but the root columns, whose couplings they give (rootBlock in dynamics.cpp), as
  // they give those of a body's columns with its ancestors' (subtreeCouplings).
  Eigen::Matrix<S, 3, Eigen::Dynamic> angularColumns;
  Vector3 cmAccel0;           // Σ ∫ a0 dm
  Vector forceExt;            // (n+P) generalized forces, all but the acceleration terms
  Vector qdExt, qddExt;       // (q_d, theta_d, slew rates) and accelerations
  Vector prescribedAcc;       // (theta_dd, slew accelerations); time only, in S to multiply massExt
  Vector rhs, qdd, scratchQ, scratchExt;
  Vector configurationRate;   // q_dot of the configuration: the speeds, or (1/2 q ⊗ omega, modal rates)
  TreeSolver<S> solver;       // of massExt's n x n block over q (with the momentum: tree_solver.hpp)
  // Eq. (5.8a): the dynamics reduced to the librational coordinates,
  // M~ q_r_dd + F~ = Q_r, from the states alone (no control torque in F~);
  // formed on request by reducedDynamics().
  bool reducedValid = false;
  InputsT<S> inputs;
  Matrix3 fltMass;
  Vector3 fltForce;
  PositiveSolver<S> solverFlexible;
  MatrixX<S> flexibleRhs;     // (n-3) x 4: [M_fr  F_f]

  // Results of the last evaluation. What depends on the time alone (orbit,
  // sun in F_s, prescribed motion, deployed lengths and their integrals) is
  // kept while the time stays the same (t is NaN until the first evaluation).
  double t = std::numeric_limits<double>::quiet_NaN();
  OrbitState orbit{};
  Vector3 sunOrbit;                           // the sun in F_s (Eq. 2.3)
  // F_c -> F_s; the matrix E of omega = E (attitude speeds) (Eq. 2.2; the identity
  // with a quaternion) and its rate
  Matrix3 attitudeMatrix, E, Edot;
  Vector3 l, sun, cm;                         // sun: F_c components
  Matrix3 secondMoments;                      // Σ ∫ r r^T dm about O_c, F_c (the evaluation's if
                                              // Model::rootFromMoments, else outputQuantities')
  Eigen::VectorXd slewAngle;                  // per slewing body
  // Environment (issue 12): the instant's state, and the loads' resultants in F_c
  // (forces; torques about O_c, then about C^f after the evaluation).
  EnvironmentState environment;
  Vector3 solarForce, solarTorque, dragForce, dragTorque;

  // What the outputs alone need (the derivatives none of it), formed on request from the
  // last evaluation by outputQuantities().
  bool outputsValid = false;
  Vector3 omegaLib, omegaLibDot;              // Eq. (3.11) and its rate
  Vector3 linearMomentum, angularMomentum;    // about O_c in F_c; then about C^f in F_s
  Vector slewTorque;
  Matrix3 Nsys, inertiaSys;                   // second moments and inertia about C^f, F_c
  S kinetic = 0, kinetic2 = 0, kinetic0 = 0, potentialGravity = 0, potentialElastic = 0;
};
using Data = DataT<double>;

// Assembles M and the generalized forces at (t, q, q_d) and solves for q_dd:
// q the configuration (Model::configurationCount()), q_d the generalized speeds.
// Returns false when the mass matrix is not positive definite or a result is
// not finite (the caller reports it). Instantiated for double and DualNumber.
template <class S>
bool evaluate(const Model& model, DataT<S>& data, double t, const Eigen::Ref<const typename DataT<S>::Vector>& q,
              const Eigen::Ref<const typename DataT<S>::Vector>& qd, const InputsT<S>& inputs);

// Body k's own share of its subtree's sums (BodyStateT: moments, resultant, torque) at the last
// evaluation: its second moments ∫ r r^T dm about O_c and its generalized forces' resultant and
// torque about O_c (F_c).
template <class S> void ownSums(const Model& model, int k, BodyStateT<S>& b);

// Forms Data::fltMass and fltForce from the last evaluation (Eq. 5.8a).
template <class S> void reducedDynamics(const Model& model, DataT<S>& data);

// Forms the output quantities of Data (energies, momenta, system inertia, slew torques, Eq. 3.11's
// rates) from the last evaluation (output_quantities.cpp).
template <class S> void outputQuantities(const Model& model, DataT<S>& data);

// Times (after `after`) where a constant-rate deployment starts or stops, or
// +infinity: there the length rate jumps and the material's momentum with it.
double nextDeploymentEvent(const Model& model, double after);

// At such a time t: the jump of q_dot that conserves the generalized momenta
// when the length rates jump (an impulsive start or stop of the deployment,
// M dq_d = -M_ql dl_d). Adds it to qd; returns false if nothing jumps.
bool applyDeploymentImpulse(const Model& model, Data& data, double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                            Eigen::Ref<Eigen::VectorXd> qd);

}  // namespace orbiflex
