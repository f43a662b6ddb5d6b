#include "model.hpp"

#include <algorithm>
#include <stdexcept>

#include "rotation.hpp"

namespace orbiflex {

namespace {
// Parents before children; a body whose parent chain never reaches B_c is part of a cycle.
std::vector<int> treeOrderOf(const Spacecraft& sc) {
  const int nb = static_cast<int>(sc.bodies.size());
  std::vector<int> order{0};
  std::vector<bool> placed(nb, false);
  placed[0] = true;
  for (std::size_t head = 0; head < order.size(); ++head)
    for (int k = 0; k < nb; ++k)
      if (!placed[k] && sc.bodies[k].parent == order[head]) {
        placed[k] = true;
        order.push_back(k);
      }
  for (int k = 0; k < nb; ++k)
    if (!placed[k]) throw std::invalid_argument(sc.bodies[k].name + ".parent: the parent chain of " + sc.bodies[k].name +
                                                " forms a cycle and never reaches the central body " + sc.bodies[0].name);
  return order;
}
}  // namespace

Model::Model(const Spacecraft& spacecraft) : spacecraft_(spacecraft), orbit_(spacecraft.orbit) {
  spacecraft_.validate();
  order_ = treeOrderOf(spacecraft_);
  const int nb = static_cast<int>(spacecraft_.bodies.size());
  for (int k = 0; k < nb; ++k) {
    const BodySpec& b = spacecraft_.bodies[k];
    bodies_.emplace_back(b, k == 0, spacecraft_.thermalOn(b), spacecraft_.stressFree);
    offset_.push_back(n_);
    n_ += bodies_.back().modeCount();
    totalMass_ += bodies_.back().mass();
    rootFromMoments_ = rootFromMoments_ && bodies_.back().thermalCount() == 0;
    facesSun_.push_back(bodies_.back().thermalCount() > 0 || (environmentActive() && b.surface.active));
    slews_.push_back(b.slew.active ? SlewProfile(b.slew) : SlewProfile());
    if (b.slew.active) slewBodies_.push_back(k);
    if (b.deploy.active) deployBodies_.push_back(k);
  }
  using Scope = Spacecraft::MassRateScope;
  rootFromMoments_ = rootFromMoments_ && !(spacecraft_.thesisMassRate && spacecraft_.massRateScope == Scope::Appendage);
  slewColumn_.assign(nb, -1);
  deployColumn_.assign(nb, -1);
  for (std::size_t s = 0; s < slewBodies_.size(); ++s) slewColumn_[slewBodies_[s]] = n_ + 1 + static_cast<int>(s);
  for (std::size_t s = 0; s < deployBodies_.size(); ++s)
    deployColumn_[deployBodies_[s]] = n_ + 1 + static_cast<int>(slewBodies_.size() + s);
  active_.resize(nb);
  for (int k : order_) {  // parents first: a body's columns start with its parent's
    std::vector<int>& cols = active_[k];
    cols = k == 0 ? std::vector<int>{0, 1, 2, n_} : active_[spacecraft_.bodies[k].parent];
    if (slewColumn_[k] >= 0) cols.push_back(slewColumn_[k]);
    if (deployColumn_[k] >= 0) cols.push_back(deployColumn_[k]);
    for (int r = 0; r < bodies_[k].modeCount(); ++r) cols.push_back(offset_[k] + r);
  }
  joints_.resize(nb);
  for (int k = 1; k < nb; ++k) {
    const BodySpec& b = spacecraft_.bodies[k];
    Joint& j = joints_[k];
    j.parent = b.parent;
    j.attach = b.attach;
    j.attachShapes.resize(6, bodies_[b.parent].shapeCount());
    j.attachShapes << bodies_[b.parent].displacementShape(b.attach), bodies_[b.parent].rotationShape(b.attach);
    j.rigidOrientation = orientationXYZ<double>(b.orientation);
    j.aligned = j.rigidOrientation == Eigen::Matrix3d::Identity();
    j.rotates = !j.attachRotation().isZero(0.0);
    for (int a = 0; a < 3; ++a) j.turnsAbout[a] = !j.attachRotation().row(a).isZero(0.0);
  }
  // Eq. (2.12a): centre of mass of the undeformed spacecraft relative to O_c.
  std::vector<Eigen::Matrix3d> C(nb);
  std::vector<Eigen::Vector3d> o(nb);
  for (int k : order_) {
    if (k == 0) {
      C[k].setIdentity();  // B_c carries F_c
      o[k].setZero();
    } else {
      const Joint& j = joints_[k];
      C[k] = C[j.parent] * j.rigidOrientation;
      o[k] = o[j.parent] + C[j.parent] * j.attach;
    }
    cm0_ += bodies_[k].mass() * o[k] + C[k] * bodies_[k].S0();
  }
  cm0_ /= totalMass_;
}

int Model::activePosition(int k, int column) const {
  const std::vector<int>& cols = active_[k];
  return static_cast<int>(std::find(cols.begin(), cols.end(), column) - cols.begin());
}

Eigen::VectorXd Model::initialState() const {
  const int nq = configurationCount();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(nq + n_);
  const Spacecraft& sc = spacecraft_;
  if (quaternion()) {
    const Eigen::Vector3d& a = sc.attitude;
    x.head<4>() = sc.initialQuaternionGiven ? Eigen::Vector4d(sc.initialQuaternion.normalized())
                                             : matrixQuaternion(attitudeMatrix(a(0), a(1), a(2)));
    // Eq. (2.2) without the orbital rate: omega relative to F_s from the Euler rates.
    x.segment<3>(nq) = sc.initialOmegaGiven ? sc.initialOmega : Eigen::Vector3d(eulerRateMatrix(a(1), a(2)) * sc.attitudeRate);
  } else {
    x.segment<3>(0) = sc.attitude;
    x.segment<3>(nq) = sc.attitudeRate;
  }
  for (int k = 0; k < bodyCount(); ++k) {
    const BodySpec& b = sc.bodies[k];
    const auto names = b.coordinateNames();
    for (std::size_t r = 0; r < names.size(); ++r) {
      auto it = b.initial.find(names[r]);
      if (it != b.initial.end()) x(configurationOffset(k) + r) = it->second;
      it = b.initial.find(names[r] + "_rate");
      if (it != b.initial.end()) x(nq + offset_[k] + r) = it->second;
    }
  }
  return x;
}

}  // namespace orbiflex
