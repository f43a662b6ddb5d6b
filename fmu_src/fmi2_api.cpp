// FMI 2.0 Model Exchange and Co-Simulation entry points: the state machines,
// value references, logging and error handling, for any Component
// (component.hpp): the spacecraft and the controllers alike. Co-Simulation
// steps are integrated by the step driver (cosimulation.hpp). Only this file sees an fmi2* type;
// the physics lives in model/ and controllers/. Every entry point catches
// every exception and reports it as fmi2Error through the logger (DESIGN §2).
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "component.hpp"
#include "cosimulation.hpp"
#include "fmi2Functions.h"

namespace {

using namespace orbiflex;

// Event and ContinuousTime are Model Exchange's, StepComplete and StepFailed Co-Simulation's.
enum class Mode { Instantiated, Initialization, Event, ContinuousTime, StepComplete, StepFailed, Terminated, Error };

const char* modeName(Mode m) {
  switch (m) {
    case Mode::Instantiated: return "Instantiated";
    case Mode::Initialization: return "InitializationMode";
    case Mode::Event: return "EventMode";
    case Mode::ContinuousTime: return "ContinuousTimeMode";
    case Mode::StepComplete: return "StepComplete";
    case Mode::StepFailed: return "StepFailed";
    case Mode::Terminated: return "Terminated";
    default: return "Error";
  }
}

struct Instance {
  std::string name;
  fmi2CallbackFunctions callbacks{};
  bool loggingOn = false;
  Mode mode = Mode::Instantiated;
  std::unique_ptr<Component> component;
  std::unique_ptr<CoSimulation> cosimulation;  // for fmi2CoSimulation only
  // fmi2SetupExperiment's tolerance and stop time (+inf when not defined)
  bool toleranceDefined = false;
  double tolerance = 0, stopTime = std::numeric_limits<double>::infinity();

  // The message is the format string itself ('%' doubled, no arguments), so that a logger that
  // does not expand printf formats (a plain ctypes callback) still receives the whole text.
  void log(fmi2Status status, const char* category, const std::string& message) const {
    if (!callbacks.logger || !(loggingOn || status >= fmi2Warning)) return;
    std::string format;
    for (char ch : message) format += ch == '%' ? std::string("%%") : std::string(1, ch);
    callbacks.logger(callbacks.componentEnvironment, name.c_str(), status, category, format.c_str());
  }
};

struct Snapshot {
  Mode mode;
  std::vector<double> state;  // Component::save()
};

struct FmiError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string resourcePath(const char* location) {
  std::string s = location ? location : "";
  if (s.rfind("file://", 0) == 0) {
    s = s.substr(7);
    if (s.rfind("localhost/", 0) == 0) s = s.substr(9);
  } else if (s.rfind("file:", 0) == 0) {
    s = s.substr(5);
  }
  std::string out;  // percent-decoding
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size()) {
      out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += s[i];
    }
  }
  if (!out.empty() && out.back() != '/') out += '/';
  return out;
}

void requireMode(const Instance& c, const std::string& function, std::initializer_list<Mode> allowed) {
  for (Mode m : allowed)
    if (c.mode == m) return;
  throw FmiError(function + " is not allowed in " + modeName(c.mode));
}

const Variable& variableAt(const Instance& c, fmi2ValueReference vr) {
  const auto& all = c.component->variables();
  if (vr >= all.size()) throw FmiError("value reference " + std::to_string(vr) + " does not exist (the model has " +
                                       std::to_string(all.size()) + " variables)");
  return all[vr];
}

// fmi2SetReal of one variable: states before initialization ends, tunable
// parameters outside continuous-time mode, inputs always.
void setValue(Instance& c, const Variable& v, double value) {
  if (!std::isfinite(value)) throw FmiError("fmi2SetReal: " + v.name + " must be finite (got " + std::to_string(value) + ")");
  const std::string function = "fmi2SetReal(" + v.name + ")";
  if (v.binding == Binding::State) requireMode(c, function, {Mode::Instantiated, Mode::Initialization});
  else if (v.binding == Binding::Parameter || v.binding == Binding::Solver)
    requireMode(c, function, {Mode::Instantiated, Mode::Initialization, Mode::Event, Mode::StepComplete});
  else if (v.binding != Binding::Input) throw FmiError("fmi2SetReal: " + v.name + " (" + v.causality + ") cannot be set");
  c.component->set(v, value);
}

void requireCount(const Instance& c, const char* what, size_t n) {
  const auto expected = static_cast<size_t>(c.component->stateCount());
  if (n != expected)
    throw FmiError("expected " + std::to_string(expected) + " " + what + " (got " + std::to_string(n) + ")");
}

CoSimulation& cosimulation(const Instance& c, const std::string& function) {
  if (!c.cosimulation) throw FmiError(function + " is a Co-Simulation function (the instance is Model Exchange)");
  return *c.cosimulation;
}

// The experiment's tolerance when fmi2SetupExperiment defined one, else solver.tolerance, and solver.max_step.
void configureSolver(Instance& c) {
  const SolverSettings settings = c.component->solverSettings();
  c.cosimulation->configure(c.toleranceDefined ? c.tolerance : settings.tolerance, settings.maxStep);
}

// Whether a snapshot's mode belongs to this instance's interface.
bool modeFits(const Instance& c, Mode m) {
  const bool meOnly = m == Mode::Event || m == Mode::ContinuousTime;
  const bool csOnly = m == Mode::StepComplete || m == Mode::StepFailed;
  return c.cosimulation ? !meOnly : !csOnly;
}

// Runs body, turning any exception into fmi2Error with a logged message.
template <class F>
fmi2Status guarded(fmi2Component comp, const char* function, F&& body) {
  if (!comp) return fmi2Error;
  auto* c = static_cast<Instance*>(comp);
  try {
    return body(*c);
  } catch (const std::exception& e) {
    c->log(fmi2Error, "logStatusError", std::string(function) + ": " + e.what());
  } catch (...) {
    c->log(fmi2Error, "logStatusError", std::string(function) + ": unknown error");
  }
  return fmi2Error;
}

// The models have Real variables only: any reference to another type is an error.
fmi2Status noVariablesOfType(fmi2Component comp, const char* function, const char* type, size_t nvr) {
  return guarded(comp, function, [&](Instance&) {
    if (nvr > 0) throw FmiError(std::string("the model has no ") + type + " variables");
    return fmi2OK;
  });
}

}  // namespace

extern "C" {

const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char* fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t, const fmi2String[]) {
  return guarded(c, "fmi2SetDebugLogging", [&](Instance& inst) {
    inst.loggingOn = loggingOn;
    return fmi2OK;
  });
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String, fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions* functions, fmi2Boolean, fmi2Boolean loggingOn) {
  auto inst = std::make_unique<Instance>();
  inst->name = instanceName ? instanceName : "orbiflex";
  if (functions) inst->callbacks = *functions;
  inst->loggingOn = loggingOn;
  try {
    if (fmuType != fmi2ModelExchange && fmuType != fmi2CoSimulation)
      throw FmiError("fmuType must be fmi2ModelExchange or fmi2CoSimulation (got " + std::to_string(fmuType) + ")");
    inst->component = makeComponent(resourcePath(fmuResourceLocation));
    if (fmuType == fmi2CoSimulation) inst->cosimulation = std::make_unique<CoSimulation>(*inst->component);
    inst->log(fmi2OK, "logAll", "instantiated " + inst->component->info().name + " with " +
                                    std::to_string(inst->component->stateCount()) + " continuous states");
    return inst.release();
  } catch (const std::exception& e) {
    inst->log(fmi2Error, "logStatusError", std::string("fmi2Instantiate: ") + e.what());
  } catch (...) {
    inst->log(fmi2Error, "logStatusError", "fmi2Instantiate: unknown error");
  }
  return nullptr;
}

void fmi2FreeInstance(fmi2Component c) { delete static_cast<Instance*>(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
  return guarded(c, "fmi2SetupExperiment", [&](Instance& inst) {
    requireMode(inst, "fmi2SetupExperiment", {Mode::Instantiated});
    if (!std::isfinite(startTime)) throw FmiError("startTime must be finite");
    if (toleranceDefined && !(tolerance > 0 && tolerance < 1))
      throw FmiError("tolerance must be > 0 and < 1 (got " + std::to_string(tolerance) + ")");
    if (stopTimeDefined && !(std::isfinite(stopTime) && stopTime >= startTime))
      throw FmiError("stopTime must be finite and >= startTime (got " + std::to_string(stopTime) + ")");
    inst.component->setStartTime(startTime);
    inst.toleranceDefined = toleranceDefined;
    inst.tolerance = tolerance;
    inst.stopTime = stopTimeDefined ? stopTime : std::numeric_limits<double>::infinity();
    return fmi2OK;
  });
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
  return guarded(c, "fmi2EnterInitializationMode", [&](Instance& inst) {
    requireMode(inst, "fmi2EnterInitializationMode", {Mode::Instantiated});
    inst.mode = Mode::Initialization;
    return fmi2OK;
  });
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
  return guarded(c, "fmi2ExitInitializationMode", [&](Instance& inst) {
    requireMode(inst, "fmi2ExitInitializationMode", {Mode::Initialization});
    inst.component->exitInitialization();
    inst.mode = Mode::Event;
    if (inst.cosimulation) {
      configureSolver(inst);
      inst.cosimulation->start();
      inst.mode = Mode::StepComplete;
      inst.log(fmi2OK, "logAll", "Co-Simulation with " + inst.cosimulation->solverName());
    }
    return fmi2OK;
  });
}

fmi2Status fmi2Terminate(fmi2Component c) {
  return guarded(c, "fmi2Terminate", [&](Instance& inst) {
    requireMode(inst, "fmi2Terminate", {Mode::Event, Mode::ContinuousTime, Mode::StepComplete, Mode::StepFailed});
    if (inst.cosimulation) {
      const CoSimulation::Counters n = inst.cosimulation->counters();
      inst.log(fmi2OK, "logAll", "Co-Simulation counters: " + std::to_string(n.steps) + " internal steps, " +
                                     std::to_string(n.rhs) + " right-hand sides, " + std::to_string(n.jacobians) +
                                     " Jacobians (" + inst.cosimulation->solverName() + ")");
    }
    inst.mode = Mode::Terminated;
    return fmi2OK;
  });
}

fmi2Status fmi2Reset(fmi2Component c) {
  return guarded(c, "fmi2Reset", [&](Instance& inst) {
    inst.component->reset();
    inst.toleranceDefined = false;
    inst.stopTime = std::numeric_limits<double>::infinity();
    inst.mode = Mode::Instantiated;
    return fmi2OK;
  });
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
  return guarded(c, "fmi2GetReal", [&](Instance& inst) {
    requireMode(inst, "fmi2GetReal", {Mode::Instantiated, Mode::Initialization, Mode::Event, Mode::ContinuousTime,
                                      Mode::StepComplete, Mode::StepFailed, Mode::Terminated});
    for (size_t i = 0; i < nvr; ++i) value[i] = inst.component->get(variableAt(inst, vr[i]));
    return fmi2OK;
  });
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
  return guarded(c, "fmi2SetReal", [&](Instance& inst) {
    requireMode(inst, "fmi2SetReal",
                {Mode::Instantiated, Mode::Initialization, Mode::Event, Mode::ContinuousTime, Mode::StepComplete});
    bool parameterSet = false;
    for (size_t i = 0; i < nvr; ++i) {
      const Variable& v = variableAt(inst, vr[i]);
      setValue(inst, v, value[i]);
      parameterSet = parameterSet || v.binding == Binding::Parameter || v.binding == Binding::Solver;
    }
    // A parameter changes the model or the solver: restart it (an input change the driver sees itself).
    if (inst.mode == Mode::StepComplete && parameterSet) configureSolver(inst);
    return fmi2OK;
  });
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference[], size_t nvr, fmi2Integer[]) {
  return noVariablesOfType(c, "fmi2GetInteger", "Integer", nvr);
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference[], size_t nvr, const fmi2Integer[]) {
  return noVariablesOfType(c, "fmi2SetInteger", "Integer", nvr);
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference[], size_t nvr, fmi2Boolean[]) {
  return noVariablesOfType(c, "fmi2GetBoolean", "Boolean", nvr);
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference[], size_t nvr, const fmi2Boolean[]) {
  return noVariablesOfType(c, "fmi2SetBoolean", "Boolean", nvr);
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference[], size_t nvr, fmi2String[]) {
  return noVariablesOfType(c, "fmi2GetString", "String", nvr);
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference[], size_t nvr, const fmi2String[]) {
  return noVariablesOfType(c, "fmi2SetString", "String", nvr);
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* state) {
  return guarded(c, "fmi2GetFMUstate", [&](Instance& inst) {
    if (!state) throw FmiError("the FMU state pointer is null");
    auto* s = *state ? static_cast<Snapshot*>(*state) : new Snapshot;
    *s = Snapshot{inst.mode, inst.component->save()};
    *state = s;
    // The solver restarts here, as it will after a restore: both continuations are the same to the last bit.
    if (inst.cosimulation) inst.cosimulation->invalidate();
    return fmi2OK;
  });
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state) {
  return guarded(c, "fmi2SetFMUstate", [&](Instance& inst) {
    if (!state) throw FmiError("the FMU state is null");
    const auto* s = static_cast<Snapshot*>(state);
    if (!modeFits(inst, s->mode))
      throw FmiError(std::string("the FMU state was taken in ") + modeName(s->mode) + ", which this instance's interface does not have");
    inst.component->restore(s->state);
    inst.mode = s->mode;
    if (inst.cosimulation) configureSolver(inst);  // the snapshot's solver settings; the solver restarts
    return fmi2OK;
  });
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* state) {
  return guarded(c, "fmi2FreeFMUstate", [&](Instance&) {
    if (state) {
      delete static_cast<Snapshot*>(*state);
      *state = nullptr;
    }
    return fmi2OK;
  });
}

// Serialized layout: doubles [mode, n, the component's n numbers].
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t* size) {
  return guarded(c, "fmi2SerializedFMUstateSize", [&](Instance&) {
    if (!state) throw FmiError("the FMU state is null");
    *size = sizeof(double) * (2 + static_cast<Snapshot*>(state)->state.size());
    return fmi2OK;
  });
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte bytes[], size_t size) {
  return guarded(c, "fmi2SerializeFMUstate", [&](Instance&) {
    if (!state) throw FmiError("the FMU state is null");
    const auto* s = static_cast<Snapshot*>(state);
    std::vector<double> v{static_cast<double>(s->mode), static_cast<double>(s->state.size())};
    v.insert(v.end(), s->state.begin(), s->state.end());
    const size_t needed = sizeof(double) * v.size();
    if (size < needed) throw FmiError("buffer of " + std::to_string(size) + " bytes is too small (need " + std::to_string(needed) + ")");
    std::memcpy(bytes, v.data(), needed);
    return fmi2OK;
  });
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte bytes[], size_t size, fmi2FMUstate* state) {
  return guarded(c, "fmi2DeSerializeFMUstate", [&](Instance& inst) {
    if (!state) throw FmiError("the FMU state pointer is null");
    const size_t count = size / sizeof(double);
    if (count < 2) throw FmiError("serialized FMU state is truncated");
    std::vector<double> v(count);
    std::memcpy(v.data(), bytes, count * sizeof(double));
    const bool modeValid = v[0] == std::floor(v[0]) && v[0] >= 0 && v[0] <= static_cast<double>(Mode::Terminated) &&
                           modeFits(inst, static_cast<Mode>(static_cast<int>(v[0])));
    if (!modeValid || !(v[1] >= 0 && v[1] == std::floor(v[1]) && v[1] <= static_cast<double>(count - 2)))
      throw FmiError("serialized FMU state is malformed or truncated");
    const auto n = static_cast<size_t>(v[1]);
    for (size_t i = 2; i < 2 + n; ++i)
      if (std::isnan(v[i])) throw FmiError("serialized FMU state holds a NaN");  // +inf: no next event
    auto s = std::make_unique<Snapshot>();
    s->mode = static_cast<Mode>(static_cast<int>(v[0]));
    s->state.assign(v.begin() + 2, v.begin() + 2 + n);
    const std::vector<double> current = inst.component->save();
    if (s->state.size() != current.size()) throw FmiError("serialized FMU state belongs to another model");
    if (*state) delete static_cast<Snapshot*>(*state);
    *state = s.release();
    return fmi2OK;
  });
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown[], size_t nUnknown,
                                        const fmi2ValueReference vKnown[], size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[]) {
  return guarded(c, "fmi2GetDirectionalDerivative", [&](Instance& inst) {
    requireMode(inst, "fmi2GetDirectionalDerivative", {Mode::Initialization, Mode::Event, Mode::ContinuousTime,
                                                       Mode::StepComplete, Mode::StepFailed, Mode::Terminated});
    std::vector<const Variable*> unknowns, knowns;
    for (size_t i = 0; i < nUnknown; ++i) {
      const Variable& v = variableAt(inst, vUnknown[i]);
      if (v.binding != Binding::Derivative && v.binding != Binding::Output && v.binding != Binding::State)
        throw FmiError("unknown " + v.name + " (" + v.causality + ") is neither a state derivative nor an output");
      unknowns.push_back(&v);
    }
    for (size_t j = 0; j < nKnown; ++j) {
      const Variable& v = variableAt(inst, vKnown[j]);
      if (v.binding != Binding::State && v.binding != Binding::Input)
        throw FmiError("known " + v.name + " (" + v.causality + ") is neither a state nor an input");
      if (!std::isfinite(dvKnown[j])) throw FmiError("the seed of " + v.name + " is not finite");
      knowns.push_back(&v);
    }
    inst.component->directionalDerivative(unknowns, knowns, dvKnown, dvUnknown);
    return fmi2OK;
  });
}

fmi2Status fmi2EnterEventMode(fmi2Component c) {
  return guarded(c, "fmi2EnterEventMode", [&](Instance& inst) {
    requireMode(inst, "fmi2EnterEventMode", {Mode::Event, Mode::ContinuousTime});
    inst.mode = Mode::Event;
    return fmi2OK;
  });
}

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo* info) {
  return guarded(c, "fmi2NewDiscreteStates", [&](Instance& inst) {
    requireMode(inst, "fmi2NewDiscreteStates", {Mode::Event});
    if (!info) throw FmiError("the event info pointer is null");
    const EventUpdate update = inst.component->newDiscreteStates();
    info->newDiscreteStatesNeeded = fmi2False;
    info->terminateSimulation = fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False;
    info->valuesOfContinuousStatesChanged = update.statesChanged ? fmi2True : fmi2False;
    info->nextEventTimeDefined = std::isfinite(update.nextEventTime) ? fmi2True : fmi2False;
    info->nextEventTime = std::isfinite(update.nextEventTime) ? update.nextEventTime + inst.component->startTime() : 0.0;
    return fmi2OK;
  });
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) {
  return guarded(c, "fmi2EnterContinuousTimeMode", [&](Instance& inst) {
    requireMode(inst, "fmi2EnterContinuousTimeMode", {Mode::Event});
    inst.mode = Mode::ContinuousTime;
    return fmi2OK;
  });
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean, fmi2Boolean* enterEventMode,
                                       fmi2Boolean* terminateSimulation) {
  return guarded(c, "fmi2CompletedIntegratorStep", [&](Instance& inst) {
    requireMode(inst, "fmi2CompletedIntegratorStep", {Mode::ContinuousTime});
    *enterEventMode = fmi2False;
    *terminateSimulation = fmi2False;
    return fmi2OK;
  });
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time) {
  return guarded(c, "fmi2SetTime", [&](Instance& inst) {
    requireMode(inst, "fmi2SetTime", {Mode::Event, Mode::ContinuousTime});
    if (!std::isfinite(time)) throw FmiError("time must be finite");
    inst.component->setTime(time);
    return fmi2OK;
  });
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
  return guarded(c, "fmi2SetContinuousStates", [&](Instance& inst) {
    requireMode(inst, "fmi2SetContinuousStates", {Mode::ContinuousTime});
    requireCount(inst, "states", nx);
    for (size_t i = 0; i < nx; ++i)
      if (!std::isfinite(x[i])) throw FmiError("state " + std::to_string(i) + " is not finite");
    inst.component->setStates(x);
    return fmi2OK;
  });
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx) {
  return guarded(c, "fmi2GetDerivatives", [&](Instance& inst) {
    requireMode(inst, "fmi2GetDerivatives", {Mode::Initialization, Mode::Event, Mode::ContinuousTime, Mode::Terminated});
    requireCount(inst, "derivatives", nx);
    inst.component->getDerivatives(derivatives);
    return fmi2OK;
  });
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real[], size_t ni) {
  return guarded(c, "fmi2GetEventIndicators", [&](Instance&) {
    if (ni != 0) throw FmiError("the model has no event indicators (asked for " + std::to_string(ni) + ")");
    return fmi2OK;
  });
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
  return guarded(c, "fmi2GetContinuousStates", [&](Instance& inst) {
    requireCount(inst, "states", nx);
    inst.component->getStates(x);
    return fmi2OK;
  });
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real nominals[], size_t nx) {
  return guarded(c, "fmi2GetNominalsOfContinuousStates", [&](Instance& inst) {
    requireCount(inst, "nominals", nx);
    size_t i = 0;
    for (const Variable& v : inst.component->variables())
      if (v.binding == Binding::State) nominals[i++] = std::isfinite(v.nominal) ? v.nominal : 1.0;
    return fmi2OK;
  });
}

// ---- Co-Simulation

// Inputs are held constant over a step (canInterpolateInputs="false", maxOutputDerivativeOrder="0").
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t nvr, const fmi2Integer[],
                                       const fmi2Real[]) {
  return guarded(c, "fmi2SetRealInputDerivatives", [&](Instance& inst) {
    cosimulation(inst, "fmi2SetRealInputDerivatives");
    if (nvr > 0) throw FmiError("the FMU cannot interpolate inputs (canInterpolateInputs=\"false\"): inputs are held over a step");
    return fmi2OK;
  });
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t nvr, const fmi2Integer[],
                                        fmi2Real[]) {
  return guarded(c, "fmi2GetRealOutputDerivatives", [&](Instance& inst) {
    cosimulation(inst, "fmi2GetRealOutputDerivatives");
    if (nvr > 0) throw FmiError("the FMU provides no output derivatives (maxOutputDerivativeOrder=\"0\")");
    return fmi2OK;
  });
}

// Integrates from the current communication point (the instance's time) by communicationStepSize.
// Bad arguments: fmi2Error, nothing changed. A failed integration: fmi2Discard, the instance back
// at the states and time of currentCommunicationPoint (fmi2LastSuccessfulTime), in StepFailed.
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean) {
  return guarded(c, "fmi2DoStep", [&](Instance& inst) {
    CoSimulation& cs = cosimulation(inst, "fmi2DoStep");
    requireMode(inst, "fmi2DoStep", {Mode::StepComplete});
    const double t = cs.time(), h = communicationStepSize, tolerance = 1e-9 * std::max(1.0, std::abs(t));
    if (!(std::isfinite(h) && h > 0)) throw FmiError("communicationStepSize must be > 0 and finite (got " + std::to_string(h) + ")");
    if (!(std::abs(currentCommunicationPoint - t) <= tolerance))
      throw FmiError("currentCommunicationPoint " + std::to_string(currentCommunicationPoint) +
                     " s is not the instance's time " + std::to_string(t) + " s");
    if (t + h > inst.stopTime + tolerance)
      throw FmiError("the step to " + std::to_string(t + h) + " s passes the stop time " + std::to_string(inst.stopTime) +
                     " s of fmi2SetupExperiment");
    try {
      cs.doStep(currentCommunicationPoint + h - t);  // lands on the master's communication point
    } catch (const StepFailed& e) {
      inst.mode = Mode::StepFailed;
      inst.log(fmi2Discard, "logStatusError", "fmi2DoStep from t = " + std::to_string(t) + " s by " + std::to_string(h) +
                                                  " s failed; the instance stays at t = " + std::to_string(t) + " s: " + e.what());
      return fmi2Discard;
    }
    return fmi2OK;
  });
}

fmi2Status fmi2CancelStep(fmi2Component c) {
  return guarded(c, "fmi2CancelStep", [&](Instance& inst) -> fmi2Status {
    cosimulation(inst, "fmi2CancelStep");
    throw FmiError("no step is pending: fmi2DoStep runs synchronously (canRunAsynchronuously=\"false\")");
  });
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind, fmi2Status*) {
  return guarded(c, "fmi2GetStatus", [&](Instance& inst) -> fmi2Status {
    cosimulation(inst, "fmi2GetStatus");
    throw FmiError("no step is pending: fmi2DoStep runs synchronously, its return value is its status");
  });
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind kind, fmi2Real* value) {
  return guarded(c, "fmi2GetRealStatus", [&](Instance& inst) {
    CoSimulation& cs = cosimulation(inst, "fmi2GetRealStatus");
    if (kind != fmi2LastSuccessfulTime) throw FmiError("the only Real status is fmi2LastSuccessfulTime (got kind " + std::to_string(kind) + ")");
    if (!value) throw FmiError("the value pointer is null");
    *value = cs.time();
    return fmi2OK;
  });
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind kind, fmi2Integer*) {
  return guarded(c, "fmi2GetIntegerStatus", [&](Instance& inst) -> fmi2Status {
    cosimulation(inst, "fmi2GetIntegerStatus");
    throw FmiError("there is no Integer status (got kind " + std::to_string(kind) + ")");
  });
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind kind, fmi2Boolean* value) {
  return guarded(c, "fmi2GetBooleanStatus", [&](Instance& inst) {
    cosimulation(inst, "fmi2GetBooleanStatus");
    if (kind != fmi2Terminated) throw FmiError("the only Boolean status is fmi2Terminated (got kind " + std::to_string(kind) + ")");
    if (!value) throw FmiError("the value pointer is null");
    *value = fmi2False;  // the model never asks to end the simulation
    return fmi2OK;
  });
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind kind, fmi2String*) {
  return guarded(c, "fmi2GetStringStatus", [&](Instance& inst) -> fmi2Status {
    cosimulation(inst, "fmi2GetStringStatus");
    throw FmiError("no step is pending (fmi2PendingStatus, kind " + std::to_string(kind) + "): fmi2DoStep runs synchronously");
  });
}

}  // extern "C"
