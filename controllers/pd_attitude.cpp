#include "pd_attitude.hpp"

#include <algorithm>
#include <stdexcept>

namespace orbiflex {

namespace {
const char* kAxis[3] = {"x", "y", "z"};
const char* kAngleAbout[3] = {"pitch", "yaw", "roll"};  // the angle about body x, y, z for small angles
}  // namespace

PdAttitude::PdAttitude(const Eigen::Vector3d& inertia, double bandwidth, double torqueMax, double stopTime)
    : Controller("pd", "PD attitude control on body-frame torques with saturation", stopTime) {
  for (int i = 0; i < 3; ++i) {
    const int k = addParameter(std::string("kp.") + kAxis[i], "N.m/rad", std::string("Attitude gain about body ") + kAxis[i],
                               inertia(i) * bandwidth * bandwidth);
    if (i == 0) kp_ = k;
  }
  for (int i = 0; i < 3; ++i) {
    const int k = addParameter(std::string("kd.") + kAxis[i], "N.m.s/rad", std::string("Rate gain about body ") + kAxis[i],
                               1.4 * inertia(i) * bandwidth);
    if (i == 0) kd_ = k;
  }
  for (int i = 0; i < 3; ++i) {
    const int k = addParameter(std::string("desired.") + kAngleAbout[i], "rad", std::string("Desired ") + kAngleAbout[i], 0.0);
    if (i == 0) desired_ = k;
  }
  torqueMax_ = addParameter("torque_max", "N.m", "Saturation of each torque component", torqueMax);
  for (int i = 0; i < 3; ++i) {
    const int k = addInput(kAngleAbout[i], "rad", std::string("Measured ") + kAngleAbout[i]);
    if (i == 0) angle_ = k;
  }
  for (int i = 0; i < 3; ++i) {
    const int k = addInput(std::string("angular_velocity.") + kAxis[i], "rad/s",
                           std::string("Measured librational angular velocity about body ") + kAxis[i]);
    if (i == 0) rate_ = k;
  }
  for (int i = 0; i < 3; ++i) {
    const int k = addOutput(std::string("torque_") + kAxis[i], "N.m", std::string("Control torque about body ") + kAxis[i]);
    if (i == 0) torque_ = k;
  }
  finishTable();
}

void PdAttitude::checkParameter(int index, double value) const {
  const bool gain = index < desired_;  // kp.*, kd.*
  if (index == torqueMax_ && !(value > 0))
    throw std::invalid_argument("torque_max must be > 0 N m (got " + std::to_string(value) + ")");
  if (gain && value < 0) throw std::invalid_argument(parameterName(index) + " must be >= 0 (got " + std::to_string(value) + ")");
}

void PdAttitude::compute(double) {
  const double limit = p_[torqueMax_];
  for (int i = 0; i < 3; ++i) {
    const double torque = -p_[kp_ + i] * (u_[angle_ + i] - p_[desired_ + i]) - p_[kd_ + i] * u_[rate_ + i];
    y_[torque_ + i] = std::clamp(torque, -limit, limit);
  }
}

}  // namespace orbiflex
