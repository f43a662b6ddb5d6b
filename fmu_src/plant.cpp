#include "plant.hpp"

#include "model/constants.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace orbiflex {

namespace {
// Tolerance of "at a time event", relative to the time.
double eventTolerance(double t) { return 1e-9 * std::max(1.0, std::abs(t)); }

// The pitch-roll-yaw sequence (Fig. 2-4) is singular at roll = +-90 deg: the map from the Euler
// rates to the angular velocity (Eq. 2.2) loses rank as cos(roll) -> 0, and the equations of
// motion grow as 1/cos(roll). Below |cos roll| = 1e-2 (within 0.57 deg of the singularity) that
// map's condition number exceeds 100, two digits of the derivatives are lost: a warning.
constexpr double kSingularityWarning = 1e-2;
// At |cos roll| below this the mass matrix is singular to working precision.
constexpr double kSingularityError = 1e-8;

std::string degrees(double angle) {
  std::ostringstream os;
  os.precision(6);
  os << angle * 180 / kPi << " deg";
  return os.str();
}
}  // namespace

Plant::Plant(const Spacecraft& spacecraft)
    : spacecraft_(spacecraft),
      initialSpacecraft_(spacecraft),
      model_(std::make_unique<Model>(spacecraft_)),
      data_(std::make_unique<Data>(*model_)),
      variables_(std::make_unique<VariableTable>(*model_)),
      x_(model_->initialState()) {}

ComponentInfo Plant::info() const {
  ComponentInfo info;
  info.name = model_->spacecraft().name;
  info.description = model_->spacecraft().description;
  info.stopTime = model_->spacecraft().orbit.period;
  // One period of the fastest uncoupled mode, so that an importer's step
  // limit per output interval (fmpy: 500) leaves room for tight tolerances.
  double fastest = 0;  // rad/s
  for (int k = 0; k < model_->bodyCount(); ++k)
    for (int r = 0; r < model_->body(k).modeCount(); ++r) fastest = std::max(fastest, model_->body(k).modalFrequency(r));
  info.outputInterval = info.stopTime / 1000.0;
  if (fastest > 0) info.outputInterval = std::min(info.outputInterval, 2.0 * kPi / fastest);
  info.providesDirectionalDerivative = true;
  return info;
}

void Plant::setStartTime(double startTime) {
  startTime_ = time_ = startTime;
  evaluated_ = false;
}

void Plant::setTime(double time) {
  time_ = time;
  evaluated_ = false;
}

void Plant::exitInitialization() {
  refreshModel();  // the Model of the final parameters (DESIGN §2): rebuilt if one was set (set, restore)
  initialized_ = true;
}

void Plant::reset() {
  spacecraft_ = initialSpacecraft_;
  modelStale_ = true;
  refreshModel();
  x_ = model_->initialState();
  inputs_ = Inputs{};
  solver_ = SolverSettings{};
  time_ = startTime_ = 0;
  pendingEvent_ = 0;
  processedEvent_ = -1;
  initialized_ = false;
}

// Rebuilds the Model after a parameter change.
void Plant::refreshModel() {
  if (!modelStale_) return;
  model_ = std::make_unique<Model>(spacecraft_);
  data_ = std::make_unique<Data>(*model_);
  tangent_.reset();
  modelStale_ = false;
  evaluated_ = false;
}

// Time since the start as the equations see it: at a time event the states
// belong to the left limit of the prescribed motion (a deployment rate
// before it jumps) until the event is processed, and to the right limit after.
double Plant::modelTime() const {
  double t = time_ - startTime_;
  const double eps = eventTolerance(t);
  if (initialized_ && std::abs(t - pendingEvent_) <= eps) t -= eps;
  else if (std::abs(t - processedEvent_) <= eps) t += eps;
  return t;
}

void Plant::evaluateModel() {
  refreshModel();
  if (evaluated_) return;
  const int n = model_->coordinateCount(), nq = model_->configurationCount();
  if (!evaluate(*model_, *data_, modelTime(), x_.head(nq), x_.tail(n), inputs_)) {
    std::ostringstream os;
    os << "equations of motion failed at t = " << time_ << " s: ";
    if (model_->quaternion())
      os << "the mass matrix is not positive definite or a value is not finite (quaternion = (" << x_(0) << ", "
         << x_(1) << ", " << x_(2) << ", " << x_(3) << "))";
    else if (std::abs(std::cos(x_(1))) < kSingularityError)
      os << "the attitude is at the Euler-angle singularity of the pitch-roll-yaw sequence (roll = " << degrees(x_(1))
         << ", |cos roll| = " << std::abs(std::cos(x_(1))) << "): pitch and yaw are not distinct there";
    else
      os << "the mass matrix is not positive definite or a value is not finite (pitch = " << x_(0)
         << " rad, roll = " << x_(1) << " rad, yaw = " << x_(2) << " rad)";
    throw std::runtime_error(os.str());
  }
  watchSingularity();
  evaluated_ = true;
}

// One warning each time the attitude comes near the singularity (Euler angles only: a quaternion has none).
void Plant::watchSingularity() {
  if (model_->quaternion()) return;
  const double c = std::abs(std::cos(x_(1)));
  if (c < kSingularityWarning && !nearSingularity_) {
    std::ostringstream os;
    os << "at t = " << time_ << " s the attitude is near the Euler-angle singularity of the pitch-roll-yaw sequence "
       << "(roll = " << degrees(x_(1)) << ", |cos roll| = " << c << " < " << kSingularityWarning
       << "): the derivatives grow as 1/cos(roll)";
    warning_ = os.str();
  }
  nearSingularity_ = c < kSingularityWarning;
}

std::string Plant::takeWarning() { return std::exchange(warning_, std::string()); }

double Plant::get(const Variable& v) {
  switch (v.binding) {
    case Binding::Time: return time_;
    case Binding::State: return x_(v.index);
    case Binding::Input: return v.index < 3 ? inputs_.generalizedTorque(v.index) : inputs_.bodyTorque(v.index - 3);
    case Binding::Parameter: return parameter(spacecraft_, v);
    case Binding::Solver: return solver_.value(v);
    case Binding::Derivative: {
      evaluateModel();
      const int nq = model_->configurationCount();
      return v.index < nq ? data_->configurationRate(v.index) : data_->qdd(v.index - nq);
    }
    case Binding::Output:
      evaluateModel();
      if (v.output == OutputKind::FltMass || v.output == OutputKind::FltForce) reducedDynamics(*model_, *data_);
      outputQuantities(*model_, *data_);
      return outputValue(*model_, *data_, v);
  }
  return 0;
}

// Parameters are checked together when the Model is built from them (Spacecraft::validate):
// before initialization ends at fmi2ExitInitializationMode, later (event mode) here.
void Plant::check(const Variable& v, double value) const {
  Component::check(v, value);
  if (v.binding == Binding::Parameter && initialized_) {
    Spacecraft candidate = spacecraft_;
    parameter(candidate, v) = value;
    candidate.validate();
  }
}

void Plant::set(const Variable& v, double value) {
  check(v, value);
  switch (v.binding) {
    case Binding::State:
      if (initialized_) throw std::invalid_argument(v.name + " is a state: set it before initialization ends");
      x_(v.index) = value;
      break;
    case Binding::Input:
      if (v.index < 3) inputs_.generalizedTorque(v.index) = value;
      else inputs_.bodyTorque(v.index - 3) = value;
      break;
    case Binding::Parameter:
      parameter(spacecraft_, v) = value;
      modelStale_ = true;
      break;
    case Binding::Solver: solver_.set(v, value); break;
    default: throw std::invalid_argument(v.name + " (" + v.causality + ") cannot be set");
  }
  evaluated_ = false;
}

void Plant::getStates(double x[]) const {
  for (int i = 0; i < x_.size(); ++i) x[i] = x_(i);
}

void Plant::setStates(const double x[]) {
  for (int i = 0; i < x_.size(); ++i) x_(i) = x[i];
  evaluated_ = false;
}

void Plant::getDerivatives(double dx[]) {
  evaluateModel();
  const int n = model_->coordinateCount(), nq = model_->configurationCount();
  for (int i = 0; i < nq; ++i) dx[i] = data_->configurationRate(i);
  for (int i = 0; i < n; ++i) dx[nq + i] = data_->qdd(i);
}

EventUpdate Plant::newDiscreteStates() {
  refreshModel();
  const int n = model_->coordinateCount(), nq = model_->configurationCount();
  const double t = time_ - startTime_;
  // A constant-rate deployment starts or stops now: its impulse changes the rates.
  EventUpdate update;
  update.statesChanged = std::abs(t - pendingEvent_) <= eventTolerance(t) &&
                         applyDeploymentImpulse(*model_, *data_, t, x_.head(nq), x_.tail(n));
  if (update.statesChanged) {
    evaluated_ = false;
    processedEvent_ = t;
  }
  pendingEvent_ = nextDeploymentEvent(*model_, t + eventTolerance(t));
  update.nextEventTime = pendingEvent_;
  return update;
}

// Exact, by automatic differentiation (model/linearization.hpp).
void Plant::directionalDerivative(const std::vector<const Variable*>& unknowns,
                                  const std::vector<const Variable*>& knowns, const double seed[], double result[]) {
  evaluateModel();  // reports a failure of the equations of motion at this point
  if (!tangent_) tangent_ = std::make_unique<TangentModel>(*model_);
  stateSeed_.setZero(x_.size());
  Inputs inputSeed;
  for (std::size_t j = 0; j < knowns.size(); ++j) {
    const Variable& v = *knowns[j];
    if (v.binding == Binding::State) stateSeed_(v.index) += seed[j];
    else if (v.index < 3) inputSeed.generalizedTorque(v.index) += seed[j];
    else inputSeed.bodyTorque(v.index - 3) += seed[j];
  }
  if (!tangent_->directional(*model_, modelTime(), x_, inputs_, stateSeed_, inputSeed))
    throw std::runtime_error("the directional derivative of the equations of motion is not finite");
  for (std::size_t i = 0; i < unknowns.size(); ++i) {
    const Variable& v = *unknowns[i];
    if (v.binding == Binding::State) result[i] = stateSeed_(v.index);  // a state as an output
    else result[i] = v.binding == Binding::Derivative ? tangent_->stateDerivative()(v.index) : tangent_->output(*model_, v);
  }
}

// Layout: [initialized, time, startTime, pendingEvent, processedEvent, x..., inputs(6), parameters...,
// solver tolerance, solver max step].
std::vector<double> Plant::save() const {
  std::vector<double> s{initialized_ ? 1.0 : 0.0, time_, startTime_, pendingEvent_, processedEvent_};
  s.insert(s.end(), x_.data(), x_.data() + x_.size());
  for (int i = 0; i < 3; ++i) s.push_back(inputs_.generalizedTorque(i));
  for (int i = 0; i < 3; ++i) s.push_back(inputs_.bodyTorque(i));
  for (const Variable& v : variables_->all())
    if (v.binding == Binding::Parameter) s.push_back(parameter(spacecraft_, v));
  s.push_back(solver_.tolerance);
  s.push_back(solver_.maxStep);
  return s;
}

void Plant::restore(const std::vector<double>& s) {
  std::size_t parameters = 0;
  for (const Variable& v : variables_->all()) parameters += v.binding == Binding::Parameter;
  const std::size_t nx = x_.size(), size = 5 + nx + 6 + parameters + 2;
  if (s.size() != size)
    throw std::invalid_argument("the FMU state has " + std::to_string(s.size()) + " numbers, this model " +
                                std::to_string(size));
  if (s[0] != 0 && s[0] != 1) throw std::invalid_argument("the FMU state's initialization flag is not 0 or 1");
  if (!std::isfinite(s[1]) || !std::isfinite(s[2])) throw std::invalid_argument("the FMU state's time is not finite");
  if (std::isnan(s[3]) || std::isnan(s[4])) throw std::invalid_argument("the FMU state's event times are NaN");
  // Every value as set() checks it, and the parameters together, before anything changes.
  Spacecraft candidate = spacecraft_;
  SolverSettings settings = solver_;
  std::size_t k = 11 + nx;
  for (const Variable& v : variables_->all()) {
    if (v.binding == Binding::State) Component::check(v, s[5 + v.index]);
    if (v.binding == Binding::Input) Component::check(v, s[5 + nx + v.index]);
    if (v.binding == Binding::Parameter) {
      Component::check(v, s[k]);
      parameter(candidate, v) = s[k++];
    }
  }
  for (const Variable& v : variables_->all())
    if (v.binding == Binding::Solver) {
      Component::check(v, s[k + v.index]);
      settings.set(v, s[k + v.index]);
    }
  candidate.validate();
  initialized_ = s[0] != 0;
  time_ = s[1];
  startTime_ = s[2];
  pendingEvent_ = s[3];
  processedEvent_ = s[4];
  for (std::size_t i = 0; i < nx; ++i) x_(i) = s[5 + i];
  for (int i = 0; i < 3; ++i) inputs_.generalizedTorque(i) = s[5 + nx + i];
  for (int i = 0; i < 3; ++i) inputs_.bodyTorque(i) = s[8 + nx + i];
  spacecraft_ = candidate;
  solver_ = settings;
  modelStale_ = true;
  refreshModel();
}

}  // namespace orbiflex
