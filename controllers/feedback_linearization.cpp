#include "feedback_linearization.hpp"

#include "model/constants.hpp"

#include <cmath>
#include <stdexcept>

namespace orbiflex {

using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {
const char* kAngle[3] = {"pitch", "roll", "yaw"};
const char* kTorque[3] = {"Q_pitch", "Q_roll", "Q_yaw"};
}  // namespace

FltController::FltController(std::string name, std::string description, double orbitalRate)
    : Controller(std::move(name), std::move(description), 2 * kPi / orbitalRate) {
  auto gains = [&](const std::string& prefix, const std::string& suffix, const std::string& unit,
                   const std::string& description, double start) {
    return perAxis([&](int i) { return addParameter(prefix + kAngle[i] + suffix, unit, description + " " + kAngle[i], start); });
  };
  // Defaults: the first gain set of §5.2, K_p = 36e4 n^2, K_v = 1.2e3 n (critically damped, Eq. 5.5).
  kp_ = gains("kp.", "", "1/s2", "Position gain K_p (Eq. 5.8b) of", 36e4 * orbitalRate * orbitalRate);
  kv_ = gains("kv.", "", "1/s", "Velocity gain K_v (Eq. 5.8b) of", 1.2e3 * orbitalRate);
  initial_ = gains("desired.", "", "rad", "Desired attitude before the maneuver:", 0.0);
  final_ = gains("desired.", "_final", "rad", "Desired attitude after the maneuver:", 0.0);
  start_ = addParameter("desired.start_time", "s", "Start of the sine-ramp maneuver of the desired attitude (Eq. 4.4)", 0.0);
  duration_ = addParameter("desired.duration", "s", "Duration of the maneuver", 600.0);
  switchOn_ = addParameter("switch_on_time", "s", "Time from which the controller acts (zero torque before)", 0.0);
  torque_ = perAxis([&](int i) {
    return addOutput(kTorque[i], "N.m", std::string("Generalized control torque on ") + kAngle[i] + " (Eq. 5.8a)");
  });
  parametersChanged();
}

void FltController::addAttitudeInputs() {
  attitude_ = perAxis([&](int i) { return addInput(kAngle[i], "rad", std::string("Measured ") + kAngle[i]); });
  perAxis([&](int i) {
    return addInput(std::string(kAngle[i]) + "_rate", "rad/s", std::string("Measured ") + kAngle[i] + " rate");
  });
}

Vector3d FltController::measuredAttitude() const { return Vector3d(u_[attitude_], u_[attitude_ + 1], u_[attitude_ + 2]); }
Vector3d FltController::measuredRate() const { return Vector3d(u_[attitude_ + 3], u_[attitude_ + 4], u_[attitude_ + 5]); }

void FltController::checkParameter(int index, double value) const {
  const bool gain = (index >= kp_ && index < kp_ + 3) || (index >= kv_ && index < kv_ + 3);
  if (gain && value < 0) throw std::invalid_argument(parameterName(index) + " must be >= 0 (got " + std::to_string(value) + ")");
  if (index == duration_ && !(value > 0)) throw std::invalid_argument("desired.duration must be > 0 s (got " + std::to_string(value) + ")");
}

void FltController::parametersChanged() {
  for (int i = 0; i < 3; ++i) {
    SlewSpec spec;
    spec.active = true;
    spec.angle = p_[final_ + i] - p_[initial_ + i];
    spec.start = p_[start_];
    spec.duration = p_[duration_];
    moving_[i] = spec.angle != 0;
    if (moving_[i]) ramp_[i] = SlewProfile(spec);
  }
}

FltController::Desired FltController::desired(double t) const {
  Desired d;
  for (int i = 0; i < 3; ++i) {
    d.q(i) = p_[initial_ + i] + (moving_[i] ? ramp_[i].angle(t) : 0.0);
    d.rate(i) = moving_[i] ? ramp_[i].rate(t) : 0.0;
    d.acceleration(i) = moving_[i] ? ramp_[i].acceleration(t) : 0.0;
  }
  return d;
}

Vector3d FltController::commandedAcceleration(const Desired& d, const Vector3d& q, const Vector3d& rate) const {
  const Vector3d kp(p_[kp_], p_[kp_ + 1], p_[kp_ + 2]), kv(p_[kv_], p_[kv_ + 1], p_[kv_ + 2]);
  return d.acceleration + kv.cwiseProduct(d.rate - rate) + kp.cwiseProduct(d.q - q);  // Eq. (5.8b)
}

void FltController::writeTorque(double t, const Matrix3d& M, const Vector3d& F, const Vector3d& v) {
  const Vector3d Q = t >= p_[switchOn_] ? Vector3d(M * v + F) : Vector3d::Zero();  // Eq. (5.8a)
  for (int i = 0; i < 3; ++i) y_[torque_ + i] = Q(i);
}

FeedbackLinearization::FeedbackLinearization(double orbitalRate)
    : FltController("flt", "Feedback linearization of pitch, roll and yaw (FLT / QCLC, thesis Eqs. 5.2, 5.8)", orbitalRate) {
  addAttitudeInputs();
  mass_ = static_cast<int>(u_.size());
  for (int i = 1; i <= 3; ++i)
    for (int j = 1; j <= 3; ++j)
      addInput("flt.M_" + std::to_string(i) + std::to_string(j), "kg.m2", "Reduced mass matrix M~ of the plant (Eq. 5.8a)");
  force_ = static_cast<int>(u_.size());
  for (int i = 1; i <= 3; ++i) addInput("flt.F_" + std::to_string(i), "N.m", "Reduced force F~ of the plant (Eq. 5.8a)");
  finishTable();
}

void FeedbackLinearization::compute(double t) {
  Matrix3d M;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) M(i, j) = u_[mass_ + 3 * i + j];
  const Vector3d F(u_[force_], u_[force_ + 1], u_[force_ + 2]);
  writeTorque(t, M, F, commandedAcceleration(desired(t), measuredAttitude(), measuredRate()));
}

namespace {
double orbitalRateOf(const Spacecraft& sc) { return 2 * kPi / sc.orbit.period; }
}  // namespace

QuasiOpenLoop::QuasiOpenLoop(const Spacecraft& spacecraft)
    : FltController("qolc", "Quasi-open-loop feedback linearization (thesis §5.3.1) of " + spacecraft.name,
                    orbitalRateOf(spacecraft)),
      model_(spacecraft),
      data_(model_) {
  addAttitudeInputs();
  const int n = model_.coordinateCount();
  if (model_.quaternion())
    throw std::invalid_argument(spacecraft.name + " has attitude: quaternion: quasi-open-loop control integrates "
                                "pitch, roll, yaw (attitude: euler)");
  if (n == 3) throw std::invalid_argument(spacecraft.name + " is rigid: quasi-open-loop control needs flexible coordinates");
  // The model's flexible states, named and starting as the spacecraft's ("model.<state>").
  const Eigen::VectorXd x0 = model_.initialState();
  std::vector<const Variable*> states(2 * n);
  const VariableTable plant(model_);
  for (const Variable& v : plant.all())
    if (v.binding == Binding::State) states[v.index] = &v;
  for (int rate = 0; rate < 2; ++rate)
    for (int i = 3; i < n; ++i) {
      const Variable& v = *states[rate * n + i];
      addState("model." + v.name, v.unit, "The controller's model: " + v.description, v.nominal, x0(rate * n + i));
    }
  q_ = qd_ = Eigen::VectorXd::Zero(n);
  rhsFlexible_ = Eigen::VectorXd::Zero(n - 3);
  massFlexible_ = Eigen::LDLT<Eigen::MatrixXd>(n - 3);
  finishTable();
}

void QuasiOpenLoop::compute(double t) {
  const int n = model_.coordinateCount(), nf = n - 3;
  // The model: q_r = q_r,d and its own flexible coordinates (§5.3.1).
  const Desired d = desired(t);
  q_.head<3>() = d.q;
  qd_.head<3>() = d.rate;
  for (int i = 0; i < nf; ++i) {
    q_(3 + i) = x_[i];
    qd_(3 + i) = x_[nf + i];
  }
  if (!evaluate(model_, data_, t, q_, qd_, none_))
    throw std::runtime_error("the controller's model failed at t = " + std::to_string(t) + " s");
  // Eq. (5.9b) with v = q_r_dd,d: M_ff q_f_dd = -M_fr q_r_dd,d - F_f.
  rhsFlexible_ = data_.rhs.tail(nf);
  rhsFlexible_.noalias() -= data_.massExt.block(3, 0, nf, 3) * d.acceleration;
  massFlexible_.compute(data_.massExt.block(3, 3, nf, nf));
  massFlexible_.solveInPlace(rhsFlexible_);
  for (int i = 0; i < nf; ++i) {
    dx_[i] = x_[nf + i];
    dx_[nf + i] = rhsFlexible_(i);
  }
  // M~ and F~ of the model's state, functions of time alone (computable off-line, the scheme's
  // advantage); v from the measured librational state.
  reducedDynamics(model_, data_);
  writeTorque(t, data_.fltMass, data_.fltForce, commandedAcceleration(d, measuredAttitude(), measuredRate()));
}

}  // namespace orbiflex
