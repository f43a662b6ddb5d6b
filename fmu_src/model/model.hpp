// The immutable Model (DESIGN §2): the tree of bodies with their modal data,
// the joint geometry, the orbit, and the layout of the generalized
// coordinates q = (pitch, roll, yaw, modal coordinates of every body).
#pragma once
#include <Eigen/Dense>
#include <memory>
#include <vector>

#include "body.hpp"
#include "orbit.hpp"
#include "slew.hpp"
#include "spacecraft.hpp"

namespace orbiflex {

struct Joint {
  int parent = -1;
  Eigen::Vector3d attach = Eigen::Vector3d::Zero();  // undeformed, parent frame
  Eigen::Matrix<double, 6, Eigen::Dynamic> attachShapes;  // Phi_parent(attach) over Theta_parent(attach), 6 x n_parent
  auto attachDisplacement() const { return attachShapes.topRows<3>(); }  // Phi_parent(attach)
  auto attachRotation() const { return attachShapes.bottomRows<3>(); }   // Theta_parent(attach)
  Eigen::Matrix3d rigidOrientation = Eigen::Matrix3d::Identity();  // Eq. (2.30a)
  bool aligned = true;   // whether rigidOrientation is the identity (the parent's axes but for the turn)
  bool rotates = false;  // whether the parent's shapes turn the joint (attachRotation is not zero)
  bool turnsAbout[3] = {false, false, false};  // whether they turn it about X, Y, Z (attachRotation's rows)
};

class Model {
 public:
  explicit Model(const Spacecraft& spacecraft);  // validates; throws std::invalid_argument

  // The generalized speeds (Kane): Euler: q_dot = (pitch, roll, yaw, modal)
  // rates; quaternion: (omega, modal rates). N = 3 + modal coordinates.
  int coordinateCount() const { return n_; }
  // The configuration: Euler: q = (pitch, roll, yaw, modal); quaternion:
  // (w, x, y, z, modal), one more. States x = (configuration, speeds).
  bool quaternion() const { return spacecraft_.quaternion(); }
  // Solar pressure or drag on (environment.hpp).
  bool environmentActive() const { return spacecraft_.environment.solarPressure || spacecraft_.environment.drag; }
  int attitudeCount() const { return quaternion() ? 4 : 3; }
  int configurationCount() const { return n_ + attitudeCount() - 3; }
  // First modal coordinate of body k in the configuration (offset(k) is in the speeds).
  int configurationOffset(int k) const { return offset_[k] + attitudeCount() - 3; }
  // Prescribed coordinates after q: theta (column n), one slew angle per slewing
  // body, then one length per deploying body.
  int prescribedCount() const { return 1 + static_cast<int>(slewBodies_.size() + deployBodies_.size()); }
  int slewColumn(int k) const { return slewColumn_[k]; }  // -1: the body does not slew
  const std::vector<int>& slewBodies() const { return slewBodies_; }
  int deployColumn(int k) const { return deployColumn_[k]; }  // -1: the body does not deploy
  const std::vector<int>& deployBodies() const { return deployBodies_; }
  const SlewProfile& slew(int k) const { return slews_[k]; }
  // Columns of (q, prescribed) on which body k's velocities can depend: the
  // attitude, theta, and the modal and slew columns of k and its ancestors.
  // In this order: the parent's columns (B_c: pitch, roll, yaw, theta), then
  // k's own slew and deployment columns, then its modal columns, on which its
  // local partial velocities are unit vectors (its own eta_dot rows).
  const std::vector<int>& activeColumns(int k) const { return active_[k]; }
  // Position of `column` in activeColumns(k) (it must be there).
  int activePosition(int k, int column) const;
  int bodyCount() const { return static_cast<int>(bodies_.size()); }
  const BodyModel& body(int k) const { return bodies_[k]; }
  const Joint& joint(int k) const { return joints_[k]; }
  int offset(int k) const { return offset_[k]; }  // first modal coordinate of body k in q
  const std::vector<int>& treeOrder() const { return order_; }  // parents before children
  // Whether the sun acts on body k through its thermal shapes or its surface loads: only these
  // bodies' local sun direction (BodyStateT::sun) is formed.
  bool facesSun(int k) const { return facesSun_[k]; }
  // Whether the mass matrix's block on the root columns (pitch, roll, yaw, theta) and their momentum
  // come from the second moments of the whole tree (dynamics.cpp: rootBlock) rather than body by body:
  // when every body's partial velocities on them are those of a rigid turn, t x r (no thermal rows,
  // whose amplitudes turn with the sun; no per-body generalized momenta for deployment_model:
  // thesis_appendage).
  bool rootFromMoments() const { return rootFromMoments_; }
  double totalMass() const { return totalMass_; }
  const Eigen::Vector3d& undeformedCentreOfMass() const { return cm0_; }  // C^i_cm, F_c
  const Orbit& orbit() const { return orbit_; }
  const Spacecraft& spacecraft() const { return spacecraft_; }
  // Initial state (configuration, speeds) from the configuration.
  Eigen::VectorXd initialState() const;

 private:
  Spacecraft spacecraft_;
  Orbit orbit_;
  std::vector<BodyModel> bodies_;
  std::vector<Joint> joints_;
  std::vector<int> offset_, order_, slewColumn_, slewBodies_, deployColumn_, deployBodies_;
  std::vector<SlewProfile> slews_;
  std::vector<std::vector<int>> active_;
  std::vector<char> facesSun_;  // read in every evaluation: bytes, not vector<bool>'s bits
  int n_ = 3;
  bool rootFromMoments_ = true;
  double totalMass_ = 0;
  Eigen::Vector3d cm0_ = Eigen::Vector3d::Zero();
};

}  // namespace orbiflex
