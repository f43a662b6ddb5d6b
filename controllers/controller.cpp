#include "controller.hpp"

#include <cmath>
#include <stdexcept>

namespace orbiflex {

Controller::Controller(std::string name, std::string description, double stopTime) {
  info_.name = std::move(name);
  info_.description = std::move(description);
  info_.stopTime = stopTime;
  info_.outputInterval = stopTime / 1000.0;
  vars_.push_back(makeVariable(Binding::Time, "time", "s", "Simulation time"));
}

int Controller::addInput(const std::string& name, const std::string& unit, const std::string& description) {
  vars_.push_back(makeVariable(Binding::Input, name, unit, description, static_cast<int>(u_.size())));
  u_.push_back(0.0);
  return vars_.back().index;
}

int Controller::addParameter(const std::string& name, const std::string& unit, const std::string& description,
                             double start) {
  vars_.push_back(makeVariable(Binding::Parameter, name, unit, description, static_cast<int>(p_.size())));
  vars_.back().start = start;
  p_.push_back(start);
  return vars_.back().index;
}

int Controller::addOutput(const std::string& name, const std::string& unit, const std::string& description) {
  vars_.push_back(makeVariable(Binding::Output, name, unit, description, static_cast<int>(y_.size())));
  y_.push_back(0.0);
  return vars_.back().index;
}

int Controller::addState(const std::string& name, const std::string& unit, const std::string& description,
                         double nominal, double start) {
  const int index = static_cast<int>(x_.size()), stateRef = static_cast<int>(vars_.size());
  vars_.push_back(makeVariable(Binding::State, name, unit, description, index));
  vars_.back().start = start;
  vars_.back().nominal = nominal;
  vars_.push_back(makeVariable(Binding::Derivative, "der(" + name + ")", unit.empty() ? "" : unit + "/s",
                               "Rate of " + name, index));
  vars_.back().derivativeOf = stateRef;
  x_.push_back(start);
  dx_.push_back(0.0);
  return index;
}

void Controller::finishTable() {
  for (const Variable& v : solver_.variables()) vars_.push_back(v);
  std::vector<int> inputs, states;
  for (std::size_t vr = 0; vr < vars_.size(); ++vr) {
    if (vars_[vr].binding == Binding::Input) inputs.push_back(static_cast<int>(vr));
    if (vars_[vr].binding == Binding::State) states.push_back(static_cast<int>(vr));
  }
  std::vector<int> all = states;
  all.insert(all.end(), inputs.begin(), inputs.end());
  for (Variable& v : vars_) {
    if (v.binding == Binding::Output) v.dependencies = v.initialDependencies = all;
    if (v.binding == Binding::Derivative) v.dependencies = v.initialDependencies = states;
  }
  initialParameters_ = p_;
  initialStates_ = x_;
}

const std::string& Controller::parameterName(int index) const {
  for (const Variable& v : vars_)
    if (v.binding == Binding::Parameter && v.index == index) return v.name;
  throw std::out_of_range("no parameter " + std::to_string(index));
}

void Controller::setParameter(const std::string& name, double value) {
  for (const Variable& v : vars_)
    if (v.binding == Binding::Parameter && v.name == name) {
      if (!std::isfinite(value)) throw std::invalid_argument(name + " must be finite (got " + std::to_string(value) + ")");
      set(v, value);
      initialParameters_[v.index] = value;
      return;
    }
  throw std::invalid_argument("unknown parameter " + name);
}

void Controller::setStartTime(double startTime) {
  startTime_ = time_ = startTime;
  computed_ = false;
}

void Controller::setTime(double time) {
  time_ = time;
  computed_ = false;
}

void Controller::exitInitialization() {
  initialized_ = true;
  computed_ = false;
}

void Controller::reset() {
  p_ = initialParameters_;
  x_ = initialStates_;
  std::fill(u_.begin(), u_.end(), 0.0);
  solver_ = SolverSettings{};
  time_ = startTime_ = 0;
  initialized_ = false;
  computed_ = false;
  parametersChanged();
}

void Controller::ensureComputed() {
  if (computed_) return;
  compute(time_ - startTime_);
  for (const Variable& v : vars_) {
    const bool computedHere = v.binding == Binding::Output || v.binding == Binding::Derivative;
    if (computedHere && !std::isfinite(v.binding == Binding::Output ? y_[v.index] : dx_[v.index]))
      throw std::runtime_error(v.name + " of " + info_.name + " is not finite at t = " + std::to_string(time_) + " s");
  }
  computed_ = true;
}

double Controller::get(const Variable& v) {
  switch (v.binding) {
    case Binding::Time: return time_;
    case Binding::State: return x_[v.index];
    case Binding::Input: return u_[v.index];
    case Binding::Parameter: return p_[v.index];
    case Binding::Solver: return solver_.value(v);
    case Binding::Derivative: ensureComputed(); return dx_[v.index];
    case Binding::Output: ensureComputed(); return y_[v.index];
  }
  return 0;
}

void Controller::set(const Variable& v, double value) {
  switch (v.binding) {
    case Binding::State:
      if (initialized_) throw std::invalid_argument(v.name + " is a state: set it before initialization ends");
      x_[v.index] = value;
      break;
    case Binding::Input: u_[v.index] = value; break;
    case Binding::Parameter:
      checkParameter(v.index, value);
      p_[v.index] = value;
      parametersChanged();
      break;
    case Binding::Solver: solver_.set(v, value); break;
    default: throw std::invalid_argument(v.name + " (" + v.causality + ") cannot be set");
  }
  computed_ = false;
}

void Controller::getStates(double x[]) const { std::copy(x_.begin(), x_.end(), x); }

void Controller::setStates(const double x[]) {
  std::copy(x, x + x_.size(), x_.begin());
  computed_ = false;
}

void Controller::getDerivatives(double dx[]) {
  ensureComputed();
  std::copy(dx_.begin(), dx_.end(), dx);
}

void Controller::directionalDerivative(const std::vector<const Variable*>&, const std::vector<const Variable*>&,
                                       const double[], double[]) {
  throw std::logic_error("the controller FMUs do not provide directional derivatives");
}

// Layout: [initialized, time, startTime, x..., u..., p..., solver tolerance, solver max step].
std::vector<double> Controller::save() const {
  std::vector<double> s{initialized_ ? 1.0 : 0.0, time_, startTime_};
  s.insert(s.end(), x_.begin(), x_.end());
  s.insert(s.end(), u_.begin(), u_.end());
  s.insert(s.end(), p_.begin(), p_.end());
  s.push_back(solver_.tolerance);
  s.push_back(solver_.maxStep);
  return s;
}

void Controller::restore(const std::vector<double>& s) {
  if (s.size() != 3 + x_.size() + u_.size() + p_.size() + 2)
    throw std::invalid_argument("the FMU state belongs to another model");
  initialized_ = s[0] != 0;
  time_ = s[1];
  startTime_ = s[2];
  auto it = s.begin() + 3;
  std::copy(it, it + x_.size(), x_.begin());
  it += x_.size();
  std::copy(it, it + u_.size(), u_.begin());
  it += u_.size();
  std::copy(it, it + p_.size(), p_.begin());
  it += p_.size();
  solver_.tolerance = it[0];
  solver_.maxStep = it[1];
  computed_ = false;
  parametersChanged();
}

}  // namespace orbiflex
