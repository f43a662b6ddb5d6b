// A PD attitude controller on body-frame torques, as a flight computer runs
// it: per body axis of B_c, torque = sat(-k_p (angle - desired) - k_d omega),
// with the angle about that axis (for small angles, pitch about x, yaw about
// y and roll about z in the pitch-roll-yaw sequence of DESIGN §3) and omega
// the librational angular velocity of Eq. (3.11), both as the plant outputs
// them, and sat() clipping at +-torque_max.
#pragma once
#include "controller.hpp"

namespace orbiflex {

class PdAttitude : public Controller {
 public:
  // Default gains give every axis of inertia I_i the natural frequency
  // `bandwidth` [rad/s] and damping ratio 0.7 (k_p = I w^2, k_d = 1.4 I w).
  PdAttitude(const Eigen::Vector3d& inertia, double bandwidth, double torqueMax, double stopTime);

 protected:
  void compute(double t) override;
  void checkParameter(int index, double value) const override;

 private:
  int kp_ = 0, kd_ = 0, desired_ = 0, torqueMax_ = 0, angle_ = 0, rate_ = 0, torque_ = 0;
};

}  // namespace orbiflex
