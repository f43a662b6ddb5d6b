// Feedback linearization of the librational coordinates (thesis §5.2-5.3):
//   Q_r = M~ v + F~,  v = q_r_dd,d + K_v (q_r_d,d - q_r_d) + K_p (q_r,d - q_r)   (Eqs. 5.2, 5.8-5.10)
// so that the error obeys e_dd + K_v e_d + K_p e = 0 (Eqs. 5.4, 5.9a).
//  * FeedbackLinearization: M~ and F~ are inputs, from the plant's own
//    outputs flt.M_ij, flt.F_i: the FLT of a rigid spacecraft (Eq. 5.2) and
//    the quasi-closed-loop control of a flexible one (QCLC, §5.3.2).
//  * QuasiOpenLoop: M~ and F~ from a model of the spacecraft carried inside
//    the controller, whose librational coordinates are their desired values
//    and whose flexible coordinates it integrates (QOLC, §5.3.1, Eq. 5.9b):
//    M~ and F~ are then functions of time alone.
// The desired attitude moves by a sine ramp (Eq. 4.4) from its initial to
// its final value; before switch_on_time the torques are zero (the MSS
// "half-way" strategy, §5.5).
#pragma once
#include <Eigen/Dense>
#include <memory>

#include "controller.hpp"
#include "model/dynamics.hpp"
#include "model/model.hpp"
#include "model/slew.hpp"

namespace orbiflex {

// Parameters and law shared by both schemes.
class FltController : public Controller {
 public:
  // orbitalRate [rad/s] only sets the default experiment (one orbit).
  FltController(std::string name, std::string description, double orbitalRate);

 protected:
  struct Desired {
    Eigen::Vector3d q, rate, acceleration;
  };
  Desired desired(double t) const;
  // v of Eq. (5.8b) for the measured q_r, q_r_d.
  Eigen::Vector3d commandedAcceleration(const Desired& d, const Eigen::Vector3d& q, const Eigen::Vector3d& rate) const;
  // Eq. (5.8a) Q_r = M~ v + F~ (zero before the switch-on time); writes the outputs.
  void writeTorque(double t, const Eigen::Matrix3d& M, const Eigen::Vector3d& F, const Eigen::Vector3d& v);
  void checkParameter(int index, double value) const override;
  void parametersChanged() override;
  void addAttitudeInputs();
  Eigen::Vector3d measuredAttitude() const;
  Eigen::Vector3d measuredRate() const;

 private:
  int kp_ = 0, kv_ = 0, initial_ = 0, final_ = 0, start_ = 0, duration_ = 0, switchOn_ = 0;
  int attitude_ = 0, torque_ = 0;
  SlewProfile ramp_[3];
  bool moving_[3] = {false, false, false};
};

class FeedbackLinearization : public FltController {
 public:
  explicit FeedbackLinearization(double orbitalRate);

 protected:
  void compute(double t) override;

 private:
  int mass_ = 0, force_ = 0;
};

class QuasiOpenLoop : public FltController {
 public:
  explicit QuasiOpenLoop(const Spacecraft& spacecraft);

 protected:
  void compute(double t) override;

 private:
  Model model_;
  Data data_;
  Eigen::VectorXd q_, qd_, rhsFlexible_;
  Eigen::LDLT<Eigen::MatrixXd> massFlexible_;
  Inputs none_;
};

}  // namespace orbiflex
