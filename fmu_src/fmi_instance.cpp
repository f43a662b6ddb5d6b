// The FMI instance both versions' entry points share (fmi_instance.hpp).
#include "fmi_instance.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "fmu_state.hpp"

namespace orbiflex {

Instance::Instance(const char* instanceName, bool loggingOn, const ModeNames& modeNames)
    : name_(instanceName ? instanceName : "orbiflex"), modeNames_(modeNames), loggingOn_(loggingOn) {}

void Instance::log(Status status, const char* category, const std::string& message) const {
  if (!(loggingOn_ || status >= Status::Warning)) return;
  if (status < Status::Warning && !categories_.empty() &&
      std::find(categories_.begin(), categories_.end(), category) == categories_.end())
    return;
  emit(status, category, message);
}

void Instance::setDebugLogging(bool on, std::size_t nCategories, const char* const categories[]) {
  requireArray(categories, "categories", nCategories, "nCategories");
  std::vector<std::string> chosen;
  for (std::size_t i = 0; i < nCategories; ++i) {
    requirePointer(categories[i], "categories[i]");
    requireLogCategory(categories[i]);
    chosen.emplace_back(categories[i]);
  }
  loggingOn_ = on;
  categories_ = std::move(chosen);
}

void Instance::createComponent(const char* location, const char* locationArgument, const char* token,
                               const char* tokenArgument, bool coSimulation) {
  component_ = identifiedComponent(location, locationArgument, token, tokenArgument, token_);
  if (coSimulation) cosimulation_ = std::make_unique<CoSimulation>(*component_);
  log(Status::OK, "logAll", "instantiated " + component_->info().name + " with " +
                                std::to_string(component_->stateCount()) + " continuous states");
}

Instance* instantiated(std::unique_ptr<Instance> instance, const char* function, const char* location,
                       const char* locationArgument, const char* token, const char* tokenArgument, bool coSimulation) {
  try {
    instance->createComponent(location, locationArgument, token, tokenArgument, coSimulation);
    return instance.release();
  } catch (const std::exception& e) {
    instance->log(Status::Error, "logStatusError", std::string(function) + ": " + e.what());
  } catch (...) {
    instance->log(Status::Error, "logStatusError", std::string(function) + ": unknown error");
  }
  return nullptr;
}

const char* Instance::modeName(Mode m) const { return modeNames_[static_cast<std::size_t>(m)]; }

void Instance::requireMode(const char* function, std::initializer_list<Mode> allowed, const char* variable) const {
  if (std::find(allowed.begin(), allowed.end(), mode_) != allowed.end()) return;
  const std::string what = variable ? std::string(function) + "(" + variable + ")" : std::string(function);
  throw FmiError(what + " is not allowed in " + modeName(mode_));
}

CoSimulation& Instance::cosimulation(const char* function) const {
  if (!cosimulation_)
    throw FmiError(std::string(function) + " is a Co-Simulation function (the instance is Model Exchange)");
  return *cosimulation_;
}

void Instance::requireModelExchange(const char* function) const {
  if (cosimulation_)
    throw FmiError(std::string(function) + " is a Model Exchange function (the instance is Co-Simulation)");
}

void Instance::configureSolver() {
  const SolverSettings settings = component_->solverSettings();
  cosimulation_->configure(toleranceDefined_ ? tolerance_ : settings.tolerance, settings.maxStep);
}

// ---- the state machine

void Instance::setUpExperiment(const char* function, bool toleranceDefined, double tolerance, double startTime,
                               bool stopTimeDefined, double stopTime) {
  requireMode(function, {Mode::Instantiated});
  checkExperiment(toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime);
  component_->setStartTime(startTime);
  toleranceDefined_ = toleranceDefined;
  tolerance_ = tolerance;
  stopTime_ = stopTimeDefined ? stopTime : std::numeric_limits<double>::infinity();
}

void Instance::enterInitializationMode(const char* function) {
  requireMode(function, {Mode::Instantiated});
  mode_ = Mode::Initialization;
}

// Model Exchange goes on in Event Mode, Co-Simulation in Step Mode with the solver started.
void Instance::exitInitializationMode(const char* function) {
  requireMode(function, {Mode::Initialization});
  component_->exitInitialization();
  mode_ = Mode::Event;
  if (cosimulation_) {
    configureSolver();
    cosimulation_->start();
    mode_ = Mode::Step;
    log(Status::OK, "logAll", "Co-Simulation with " + cosimulation_->solverName());
  }
}

void Instance::terminate(const char* function) {
  requireMode(function, {Mode::Event, Mode::ContinuousTime, Mode::Step, Mode::StepFailed});
  mode_ = Mode::Terminated;
}

void Instance::logSolverCounters() const {
  if (!cosimulation_) return;
  const CoSimulation::Counters n = cosimulation_->counters();
  log(Status::OK, "logAll", "Co-Simulation counters: " + std::to_string(n.steps) + " internal steps, " +
                                std::to_string(n.rhs) + " right-hand sides, " + std::to_string(n.jacobians) +
                                " Jacobians (" + cosimulation_->solverName() + ")");
}

void Instance::reset() {
  component_->reset();
  if (cosimulation_) cosimulation_->invalidate();
  toleranceDefined_ = false;
  stopTime_ = std::numeric_limits<double>::infinity();
  mode_ = Mode::Instantiated;
}

// ---- values

void Instance::getValues(const std::uint32_t vr[], std::size_t n, double values[]) const {
  for (std::size_t i = 0; i < n; ++i) values[i] = component_->get(variableAt(*component_, vr[i]));
}

// One variable: states before initialization ends, tunable parameters in Instantiated,
// Initialization, Event and Step Mode, inputs always.
void Instance::setValue(const char* function, const Variable& v, double value) {
  if (v.binding == Binding::State) requireMode(function, {Mode::Instantiated, Mode::Initialization}, v.name.c_str());
  else if (v.binding == Binding::Parameter || v.binding == Binding::Solver)
    requireMode(function, {Mode::Instantiated, Mode::Initialization, Mode::Event, Mode::Step}, v.name.c_str());
  else if (v.binding != Binding::Input) throw FmiError(v.name + " (" + v.causality + ") cannot be set");
  component_->set(v, value);
}

void Instance::setValues(const char* function, const std::uint32_t vr[], std::size_t n, const double values[]) {
  requireMode(function, {Mode::Instantiated, Mode::Initialization, Mode::Event, Mode::ContinuousTime, Mode::Step});
  bool parameterSet = false;
  for (std::size_t i = 0; i < n; ++i) {
    const Variable& v = variableAt(*component_, vr[i]);
    setValue(function, v, values[i]);
    parameterSet = parameterSet || v.binding == Binding::Parameter || v.binding == Binding::Solver;
  }
  // A parameter changes the model or the solver: restart it (an input change the driver sees itself).
  if (mode_ == Mode::Step && parameterSet) configureSolver();
}

void Instance::directionalDerivative(const char* function, const std::uint32_t unknownRefs[], std::size_t nUnknowns,
                                     const std::uint32_t knownRefs[], std::size_t nKnowns, const double seed[],
                                     double sensitivity[]) const {
  requireMode(function, {Mode::Initialization, Mode::Event, Mode::ContinuousTime, Mode::Step, Mode::StepFailed,
                         Mode::Terminated});
  std::vector<const Variable*> unknowns, knowns;
  directionalVariables(*component_, unknownRefs, nUnknowns, knownRefs, nKnowns, seed, unknowns, knowns);
  component_->directionalDerivative(unknowns, knowns, seed, sensitivity);
}

// ---- Model Exchange

void Instance::enterEventMode(const char* function) {
  requireMode(function, {Mode::Event, Mode::ContinuousTime});
  mode_ = Mode::Event;
}

DiscreteStatesUpdate Instance::updateDiscreteStates(const char* function) {
  requireMode(function, {Mode::Event});
  const EventUpdate update = component_->newDiscreteStates();
  DiscreteStatesUpdate out;
  out.valuesOfContinuousStatesChanged = update.statesChanged;
  out.nextEventTimeDefined = std::isfinite(update.nextEventTime);
  if (out.nextEventTimeDefined) out.nextEventTime = update.nextEventTime + component_->startTime();
  return out;
}

void Instance::enterContinuousTimeMode(const char* function) {
  requireMode(function, {Mode::Event});
  mode_ = Mode::ContinuousTime;
}

void Instance::completedIntegratorStep(const char* function) const { requireMode(function, {Mode::ContinuousTime}); }

void Instance::setTime(const char* function, double time) {
  requireMode(function, {Mode::Event, Mode::ContinuousTime});
  if (!std::isfinite(time)) throw FmiError("time must be finite");
  component_->setTime(time);
}

void Instance::setContinuousStates(const char* function, const double x[], std::size_t nx) {
  requireMode(function, {Mode::ContinuousTime});
  requireStateCount(*component_, "states", nx);
  for (std::size_t i = 0; i < nx; ++i)
    if (!std::isfinite(x[i])) throw FmiError("state " + std::to_string(i) + " is not finite");
  component_->setStates(x);
}

void Instance::getDerivatives(const char* function, double derivatives[], std::size_t nx) const {
  requireMode(function, {Mode::Initialization, Mode::Event, Mode::ContinuousTime, Mode::Terminated});
  requireStateCount(*component_, "derivatives", nx);
  component_->getDerivatives(derivatives);
}

void Instance::getContinuousStates(double x[], std::size_t nx) const {
  requireStateCount(*component_, "states", nx);
  component_->getStates(x);
}

void Instance::getNominals(double nominals[], std::size_t nx) const {
  requireStateCount(*component_, "nominals", nx);
  stateNominals(*component_, nominals);
}

// ---- Co-Simulation

Status Instance::doStep(const char* function, const char* setBy, double currentCommunicationPoint, double h,
                        Mode failedMode) {
  CoSimulation& cs = cosimulation(function);
  requireMode(function, {Mode::Step});
  const double t = cs.time();
  checkStep(t, currentCommunicationPoint, h, stopTime_, setBy);
  try {
    cs.doStep(currentCommunicationPoint + h - t);  // lands on the master's communication point
  } catch (const StepFailed& e) {
    mode_ = failedMode;
    log(Status::Discard, "logStatusError", std::string(function) + " from t = " + std::to_string(t) + " s by " +
                                               std::to_string(h) + " s failed; the instance stays at t = " +
                                               std::to_string(t) + " s: " + e.what());
    return Status::Discard;
  }
  return Status::OK;
}

void Instance::noOutputDerivatives(const char* function, std::size_t nvr) const {
  cosimulation(function);
  if (nvr > 0) throw FmiError("the FMU provides no output derivatives (maxOutputDerivativeOrder=\"0\")");
}

// ---- FMU states

FmuState& Instance::stateOf(void* state, const std::string& argument) const {
  return importedState(state, token_, *component_, kModeCount, argument.c_str());
}

void Instance::requireModeFits(const FmuState& s, const char* argument) const {
  const auto m = static_cast<Mode>(s.mode);
  if (!modeName(m))
    throw FmiError(std::string(argument) + " is refused: its mode " + std::to_string(s.mode) + " does not exist");
  const bool meOnly = m == Mode::Event || m == Mode::ContinuousTime;
  const bool csOnly = m == Mode::Step || m == Mode::StepFailed;
  if (cosimulation_ ? meOnly : csOnly)
    throw FmiError(std::string(argument) + " is refused: it was taken in " + modeName(m) +
                   ", which this instance's interface does not have");
}

// A state handed in (*state not NULL) is reused, whatever it held.
void Instance::getFMUState(const char* argument, void** state) {
  requirePointer(state, argument);
  FmuState snapshot = captureState(*component_, token_, static_cast<std::uint32_t>(mode_));
  if (*state) stateOf(*state, std::string("*") + argument) = std::move(snapshot);
  else *state = new FmuState(std::move(snapshot));
  // The solver restarts here, as it will after a restore: both continuations are the same to the last bit.
  if (cosimulation_) cosimulation_->invalidate();
}

// Refused whole (the instance unchanged) unless the state is this FMU's and every value in it
// passes the checks that setting it makes (Component::restore).
void Instance::setFMUState(const char* argument, void* state) {
  const FmuState& s = stateOf(state, argument);
  requireModeFits(s, argument);
  try {
    component_->restore(s.values);
  } catch (const std::invalid_argument& e) {
    throw FmiError(std::string(argument) + " is refused: " + e.what());
  }
  mode_ = static_cast<Mode>(s.mode);
  if (cosimulation_) configureSolver();  // the snapshot's solver settings; the solver restarts
}

void Instance::freeFMUState(const char* argument, void** state) const {
  if (state && *state) {
    delete &stateOf(*state, std::string("*") + argument);
    *state = nullptr;
  }
}

void Instance::serializedFMUStateSize(const char* argument, void* state, std::size_t* size) const {
  const std::size_t n = serializeState(stateOf(state, argument)).size();
  requirePointer(size, "size");
  *size = n;
}

void Instance::serializeFMUState(const char* argument, void* state, void* bytes, std::size_t size) const {
  const std::vector<unsigned char> data = serializeState(stateOf(state, argument));
  requirePointer(bytes, "serializedState");
  if (size < data.size())
    throw FmiError("argument size = " + std::to_string(size) + " is too small (the state needs " +
                   std::to_string(data.size()) + " bytes)");
  std::memcpy(bytes, data.data(), data.size());
}

// The bytes are checked (format, checksum, this FMU's token, structure and interface) here; the
// values when the state is restored.
void Instance::deserializeFMUState(const char* argument, const void* bytes, std::size_t size, void** state) const {
  requirePointer(bytes, "serializedState");
  requirePointer(state, argument);
  FmuState s;
  try {
    s = deserializeState(static_cast<const unsigned char*>(bytes), size);
    checkState(s, token_, *component_, kModeCount);
  } catch (const std::invalid_argument& e) {
    throw FmiError(std::string("serializedState is refused: ") + e.what());
  }
  requireModeFits(s, "serializedState");
  if (*state) stateOf(*state, std::string("*") + argument) = std::move(s);
  else *state = new FmuState(std::move(s));
}

}  // namespace orbiflex
