// One body of the tree as modal data (DESIGN §4.1): material points with
// masses, undeformed positions and mode-shape vectors, the shape integrals
// precomputed from them, and the modal stiffness. Immutable after build.
#pragma once
#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "modes.hpp"
#include "slew.hpp"
#include "spacecraft.hpp"

namespace orbiflex {

// A sparse map from the shape coordinates x to a small result per shape column r: the
// terms (target, source, value) of column r add value * x(source) to entry `target` of
// r's result. Only the entries that can be nonzero are kept (a beam's Y and Z bending
// modes do not couple in K or the modal mass, a mode along one axis fills one entry of
// ∫ Phi_r Phi_s^T dm): the others are exact zeros, so skipping them changes no sum.
struct ModeCoupling {
  struct Term {
    int target, source;
    double value;
  };
  struct Range {
    const Term *first, *last;
    const Term* begin() const { return first; }
    const Term* end() const { return last; }
  };
  std::vector<Term> terms;
  std::vector<int> start;  // column r's terms are [start[r], start[r + 1])
  Range of(int r) const { return {terms.data() + start[r], terms.data() + start[r + 1]}; }
};

// The shape integrals of one body in its local frame, u = rho + Phi zeta.
struct ShapeIntegrals {
  double mass = 0;
  Eigen::Vector3d S0 = Eigen::Vector3d::Zero();  // ∫ rho dm
  Eigen::Matrix3Xd S1;                           // ∫ Phi dm
  Eigen::Matrix3d N0 = Eigen::Matrix3d::Zero();  // ∫ rho rho^T dm
  std::vector<Eigen::Matrix3d> P0;               // ∫ Phi_r rho^T dm
  std::vector<Eigen::Matrix3d> Q;                // ∫ Phi_r Phi_s^T dm, row-major (r, s)
  Eigen::MatrixXd modalMass;                     // ∫ Phi^T Phi dm
  Eigen::MatrixXd K;                             // Eq. (2.40) quadratic form
  Eigen::MatrixXd C;                             // modal damping, n x n, diagonal
  // The same integrals laid out for the equations of motion (BodyModel::formCouplings):
  std::vector<Eigen::Matrix3d> P0T;  // P0_r^T, stored (N's update adds it entry by entry)
  ModeCoupling QTerms;     // P_r = P0_r + Σ_s zeta_s Q_rs: target the entry of P_r (column-major)
  ModeCoupling spinTerms;  // Σ_s zeta_d_s axial(Q_sr) = Σ_s zeta_d_s ∫ Phi_r x Phi_s dm: target the component
  ModeCoupling KTerms;     // row r of K (target 0)
  ModeCoupling massTerms;  // row r of modalMass (target 0)
};

// Shape columns: the n elastic modes (states eta); with thermal deformation
// on, the quasi-static parabolic thermal shapes (Eqs. 2.17-2.18) tau = x^2/2
// along Y and Z (beam) or Z (plate), whose amplitudes c = cos(incidence)/l*
// follow from the sun direction; for a deploying body (§4.5), three velocity
// fields of the material as it slides out along X at the rate l_dot:
//   e_x, G_r = (1 - xi) dPhi_r/dxi and H_r = (1 - xi)^2 d2Phi_r/dxi2 - 2 (1 - xi) dPhi_r/dxi,
// so that the material velocity is Phi eta_d + l_d (e_x + eta_r G_r / l) and
// its acceleration adds 2 (l_d/l) eta_d_r G_r + (l_d/l)^2 eta_r H_r (Eq. 4.7).
class BodyModel {
 public:
  BodyModel(const BodySpec& spec, bool central, bool thermal, bool stressFree);

  int modeCount() const { return n_; }
  int thermalCount() const { return nt_; }
  int shapeCount() const { return n_ + nt_ + (deploying_ ? 2 * n_ + 1 : 0); }
  double thermalLength() const { return thermalLength_; }
  // Row r of the local sun direction that the thermal amplitude r responds to (Eq. 2.17).
  int thermalAxis(int r) const { return kind_ == BodyKind::Beam ? 1 + r : 2; }
  double mass() const { return fixed_.mass; }

  // Deployment: the length profile and the integrals at a length l.
  bool deploying() const { return deploying_; }
  const SlewProfile& deployProfile() const { return deployProfile_; }  // l(t) - l(start)
  double deployStartLength() const { return deployFrom_; }
  double fullLength() const { return length_; }
  double width() const { return width_; }
  double lineDensity() const { return fixed_.mass / length_; }  // mass per unit deployed length
  int deployFirstColumn() const { return n_ + nt_; }             // e_x, then G_1..G_n, H_1..H_n
  void integralsAt(double length, ShapeIntegrals& out) const;
  const std::vector<BeamFunction>& xFunctions() const { return xFunctions_; }
  const std::vector<BeamFunction>& yFunctions() const { return yFunctions_; }

  // Elastic displacement shapes Phi(p) (3 x shapeCount) and linearized rotation shapes
  // Theta(p) (3 x shapeCount: rotation about local X, Y, Z per unit modal coordinate) at
  // a point p of the undeformed body, local frame. Theta gives the joint
  // rotation of a child attached at p (Eq. 2.31b for beams, 2.31c for plates).
  Eigen::Matrix3Xd displacementShape(const Eigen::Vector3d& p) const;
  Eigen::Matrix3Xd rotationShape(const Eigen::Vector3d& p) const;
  // The point whose deflection the tip outputs report (Eq. 4.1, 4.2a), and
  // the shapes there and at the body's origin (the boom centre of Eq. 4.3).
  Eigen::Vector3d tipPoint() const;
  const Eigen::Matrix3Xd& tipShape() const { return tipShape_; }
  const Eigen::Matrix3Xd& originShape() const { return originShape_; }

  // FE node i of a modal body: its translation (rows 0-2) and rotation (rows 3-5) shapes.
  const ModalData& feModel() const { return fe_; }
  // A modal body with a consistent mass matrix: the rotated modes Y_{a,r} (6n x 3k, column
  // a + 3 r) of consistent_mass.hpp, whose kinetic energy in M the integrals hold.
  const Eigen::MatrixXd& rotatedModes() const { return rotatedModes_; }

  // Material points (used to form the integrals; the slow test path sums over them; none for a
  // modal body with a consistent mass matrix),
  // at the full length.
  const std::vector<double>& nodeMass() const { return nodeMass_; }
  const std::vector<Eigen::Vector3d>& nodePosition() const { return nodePos_; }
  const std::vector<Eigen::Matrix3Xd>& nodeShape() const { return nodeShape_; }

  // Shape integrals (a deploying body: at its starting length).
  const ShapeIntegrals& integrals() const { return fixed_; }
  const Eigen::Vector3d& S0() const { return fixed_.S0; }
  const Eigen::Matrix3Xd& S1() const { return fixed_.S1; }
  const Eigen::Matrix3d& N0() const { return fixed_.N0; }
  const Eigen::Matrix3d& P0(int r) const { return fixed_.P0[r]; }
  const Eigen::Matrix3d& Q(int r, int s) const { return fixed_.Q[r * shapeCount() + s]; }
  const Eigen::MatrixXd& modalMass() const { return fixed_.modalMass; }
  // Eq. (2.40) quadratic form over all shape columns (thermal rows and columns
  // are zero in the stress-free variant).
  const Eigen::MatrixXd& stiffness() const { return fixed_.K; }
  const Eigen::MatrixXd& damping() const { return fixed_.C; }
  // Uncoupled angular frequency sqrt(k_rr / m_rr) of mode r, rad/s.
  double modalFrequency(int r) const { return std::sqrt(fixed_.K(r, r) / fixed_.modalMass(r, r)); }

 private:
  void addBeamNodes(const BodySpec& spec, bool stressFree);
  void addPlateNodes(const BodySpec& spec, bool stressFree);
  void addRigidNodes(const BodySpec& spec);
  void addModalNodes(const BodySpec& spec);
  void formIntegrals();
  void formModalStiffness();
  void zeroRoundOff(ShapeIntegrals& I) const;
  void formCouplings(ShapeIntegrals& I) const;
  void updateCouplings(ShapeIntegrals& I) const;
  void formDeploymentMoments();
  Eigen::Matrix3Xd deploymentShapes(double xi, double y) const;  // e_x, G_r, H_r at (xi, y)
  double thermalCoordinate(double x) const { return x; }  // distance from the root (B_c: the centre)
  double xi(double x) const { return x / length_ + (central_ ? 0.5 : 0.0); }
  double zeta(double y) const { return y / width_ + 0.5; }

  BodyKind kind_;
  bool central_;
  int n_ = 0, nt_ = 0, modesS_ = 0, modesT_ = 0;
  double length_ = 0, width_ = 0, thermalLength_ = 0, damping_ = 0;
  std::vector<BeamFunction> xFunctions_, yFunctions_;
  std::vector<double> nodeMass_;
  std::vector<Eigen::Vector3d> nodePos_;
  std::vector<Eigen::Matrix3Xd> nodeShape_;
  ShapeIntegrals fixed_;
  ModalData fe_;  // kind: modal, the FE nodes and their shapes
  Eigen::MatrixXd rotatedModes_;
  Eigen::Matrix3Xd tipShape_, originShape_;
  // Deployment: moments per unit deployed mass over xi in [0, 1] (y across a plate),
  // and the stiffness parts that scale as l^-3, l^-1 and l^1 (at the full length).
  bool deploying_ = false;
  double deployFrom_ = 0;
  SlewProfile deployProfile_;
  double mXi_ = 0, mY_ = 0, mXi2_ = 0, mXiY_ = 0, mY2_ = 0;
  Eigen::Matrix3Xd mPhi_, mPhiXi_, mPhiY_;
  std::vector<Eigen::Matrix3d> mPhiPhi_;
  Eigen::MatrixXd Kxx_, Kmix_, Kyy_;
};

// Gauss-Legendre nodes and weights on [0, 1].
void gaussLegendre(int n, std::vector<double>& x, std::vector<double>& w);

}  // namespace orbiflex
