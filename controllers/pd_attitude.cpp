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
  const std::string body = "about body ";
  kp_ = perAxis([&](int i) {
    return addParameter(std::string("kp.") + kAxis[i], "N.m/rad", "Attitude gain " + body + kAxis[i],
                        inertia(i) * bandwidth * bandwidth);
  });
  kd_ = perAxis([&](int i) {
    return addParameter(std::string("kd.") + kAxis[i], "N.m.s/rad", "Rate gain " + body + kAxis[i],
                        1.4 * inertia(i) * bandwidth);
  });
  desired_ = perAxis([&](int i) {
    return addParameter(std::string("desired.") + kAngleAbout[i], "rad", std::string("Desired ") + kAngleAbout[i], 0.0);
  });
  torqueMax_ = addParameter("torque_max", "N.m", "Saturation of each torque component", torqueMax);
  angle_ = perAxis([&](int i) { return addInput(kAngleAbout[i], "rad", std::string("Measured ") + kAngleAbout[i]); });
  rate_ = perAxis([&](int i) {
    return addInput(std::string("angular_velocity.") + kAxis[i], "rad/s",
                    "Measured librational angular velocity " + body + kAxis[i]);
  });
  torque_ = perAxis([&](int i) {
    return addOutput(std::string("torque_") + kAxis[i], "N.m", "Control torque " + body + kAxis[i]);
  });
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
