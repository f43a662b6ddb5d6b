// FMI 2.0 Model Exchange entry points: the state machine, value references,
// logging and error handling. Only this file sees an fmi2* type; the physics
// lives in model/. Every entry point catches every exception and reports it
// as fmi2Error through the logger (DESIGN §2).
#include <cmath>
#include <cstring>
#include <exception>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "fmi2Functions.h"
#include "model/dynamics.hpp"
#include "model/linearization.hpp"
#include "model/model.hpp"
#include "model/spacecraft.hpp"
#include "model/variables.hpp"

namespace {

using namespace orbiflex;

enum class Mode { Instantiated, Initialization, Event, ContinuousTime, Terminated, Error };

const char* modeName(Mode m) {
  switch (m) {
    case Mode::Instantiated: return "Instantiated";
    case Mode::Initialization: return "InitializationMode";
    case Mode::Event: return "EventMode";
    case Mode::ContinuousTime: return "ContinuousTimeMode";
    case Mode::Terminated: return "Terminated";
    default: return "Error";
  }
}

struct Instance {
  std::string name;
  fmi2CallbackFunctions callbacks{};
  bool loggingOn = false;
  Mode mode = Mode::Instantiated;
  Spacecraft spacecraft;            // the tunable parameters live here
  Spacecraft initialSpacecraft;     // for fmi2Reset
  std::unique_ptr<Model> model;
  std::unique_ptr<Data> data;
  std::unique_ptr<VariableTable> variables;
  Eigen::VectorXd x;                // (q, q_dot)
  Inputs inputs;
  double time = 0, startTime = 0;
  double pendingEvent = 0;          // next time event (deployment start or stop), since start
  double processedEvent = -1;       // the last one whose impulse was applied
  bool modelStale = false, evaluated = false;
  std::unique_ptr<TangentModel> tangent;  // of the current Model, made by the first directional derivative
  Eigen::VectorXd stateSeed;              // its direction in the states

  void log(fmi2Status status, const char* category, const std::string& message) const {
    if (callbacks.logger && (loggingOn || status >= fmi2Warning))
      callbacks.logger(callbacks.componentEnvironment, name.c_str(), status, category, "%s", message.c_str());
  }
};

struct Snapshot {
  Mode mode;
  double time, startTime, pendingEvent, processedEvent;
  Eigen::VectorXd x;
  Inputs inputs;
  std::vector<double> parameters;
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

void requireMode(const Instance& c, const char* function, std::initializer_list<Mode> allowed) {
  for (Mode m : allowed)
    if (c.mode == m) return;
  throw FmiError(std::string(function) + " is not allowed in " + modeName(c.mode));
}

// Rebuilds the Model after a parameter change; the message names the parameter.
void refreshModel(Instance& c) {
  if (!c.modelStale) return;
  c.model = std::make_unique<Model>(c.spacecraft);
  c.data = std::make_unique<Data>(*c.model);
  c.tangent.reset();
  c.modelStale = false;
  c.evaluated = false;
}

// The model time at which the equations are evaluated. At a time event the
// states belong to the left limit of the prescribed motion (a deployment rate
// before it jumps) until the event is processed, and to the right limit after.
double evaluationTime(const Instance& c) {
  double t = c.time - c.startTime;
  const double eps = 1e-9 * std::max(1.0, std::abs(t));
  if (c.mode != Mode::Instantiated && std::abs(t - c.pendingEvent) <= eps) t -= eps;
  else if (std::abs(t - c.processedEvent) <= eps) t += eps;
  return t;
}

void evaluateModel(Instance& c) {
  refreshModel(c);
  if (c.evaluated) return;
  const int n = c.model->coordinateCount();
  if (!evaluate(*c.model, *c.data, evaluationTime(c), c.x.head(n), c.x.tail(n), c.inputs)) {
    std::ostringstream os;
    os << "equations of motion failed at t = " << c.time
       << " s: the mass matrix is not positive definite or a value is not finite (pitch = " << c.x(0)
       << " rad, roll = " << c.x(1) << " rad, yaw = " << c.x(2) << " rad)";
    throw FmiError(os.str());
  }
  c.evaluated = true;
}

const Variable& variableAt(const Instance& c, fmi2ValueReference vr) {
  const auto& all = c.variables->all();
  if (vr >= all.size()) throw FmiError("value reference " + std::to_string(vr) + " does not exist (the model has " +
                                       std::to_string(all.size()) + " variables)");
  return all[vr];
}

double getValue(Instance& c, const Variable& v) {
  switch (v.binding) {
    case Binding::Time: return c.time;
    case Binding::State: return c.x(v.index);
    case Binding::Input: return v.index < 3 ? c.inputs.generalizedTorque(v.index) : c.inputs.bodyTorque(v.index - 3);
    case Binding::Parameter: return parameter(c.spacecraft, v);
    case Binding::Derivative: {
      evaluateModel(c);
      const int n = c.model->coordinateCount();
      return v.index < n ? c.x(n + v.index) : c.data->qdd(v.index - n);
    }
    case Binding::Output:
      evaluateModel(c);
      if (v.output == OutputKind::FltMass || v.output == OutputKind::FltForce) reducedDynamics(*c.model, *c.data);
      return outputValue(*c.model, *c.data, c.x, v);
  }
  return 0;
}

void setValue(Instance& c, const Variable& v, double value) {
  if (!std::isfinite(value)) throw FmiError("fmi2SetReal: " + v.name + " must be finite (got " + std::to_string(value) + ")");
  switch (v.binding) {
    case Binding::State:
      requireMode(c, ("fmi2SetReal(" + v.name + ")").c_str(), {Mode::Instantiated, Mode::Initialization});
      c.x(v.index) = value;
      break;
    case Binding::Input:
      if (v.index < 3) c.inputs.generalizedTorque(v.index) = value;
      else c.inputs.bodyTorque(v.index - 3) = value;
      break;
    case Binding::Parameter:
      requireMode(c, ("fmi2SetReal(" + v.name + ")").c_str(), {Mode::Instantiated, Mode::Initialization, Mode::Event});
      parameter(c.spacecraft, v) = value;
      c.modelStale = true;
      break;
    default: throw FmiError("fmi2SetReal: " + v.name + " (" + v.causality + ") cannot be set");
  }
  c.evaluated = false;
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

// The model has Real variables only: any reference to another type is an error.
fmi2Status noVariablesOfType(fmi2Component comp, const char* function, const char* type, size_t nvr) {
  return guarded(comp, function, [&](Instance&) {
    if (nvr > 0) throw FmiError(std::string("the model has no ") + type + " variables");
    return fmi2OK;
  });
}

std::vector<double> parameterValues(Instance& c) {
  std::vector<double> values;
  for (const Variable& v : c.variables->all())
    if (v.binding == Binding::Parameter) values.push_back(parameter(c.spacecraft, v));
  return values;
}

void restore(Instance& c, const Snapshot& s) {
  c.mode = s.mode;
  c.time = s.time;
  c.startTime = s.startTime;
  c.pendingEvent = s.pendingEvent;
  c.processedEvent = s.processedEvent;
  c.x = s.x;
  c.inputs = s.inputs;
  std::size_t i = 0;
  for (const Variable& v : c.variables->all())
    if (v.binding == Binding::Parameter) parameter(c.spacecraft, v) = s.parameters.at(i++);
  c.modelStale = true;
  c.evaluated = false;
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
    if (fmuType != fmi2ModelExchange) throw FmiError("this FMU supports Model Exchange only");
    const std::string path = resourcePath(fmuResourceLocation) + "spacecraft.json";
    inst->spacecraft = readSpacecraft(path);
    inst->initialSpacecraft = inst->spacecraft;
    inst->model = std::make_unique<Model>(inst->spacecraft);
    inst->data = std::make_unique<Data>(*inst->model);
    inst->variables = std::make_unique<VariableTable>(*inst->model);
    inst->x = inst->model->initialState();
    inst->log(fmi2OK, "logAll", "instantiated " + inst->spacecraft.name + " with " +
                                    std::to_string(inst->model->coordinateCount()) + " generalized coordinates");
    return inst.release();
  } catch (const std::exception& e) {
    inst->log(fmi2Error, "logStatusError", std::string("fmi2Instantiate: ") + e.what());
  }
  return nullptr;
}

void fmi2FreeInstance(fmi2Component c) { delete static_cast<Instance*>(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean, fmi2Real, fmi2Real startTime, fmi2Boolean, fmi2Real) {
  return guarded(c, "fmi2SetupExperiment", [&](Instance& inst) {
    requireMode(inst, "fmi2SetupExperiment", {Mode::Instantiated});
    if (!std::isfinite(startTime)) throw FmiError("startTime must be finite");
    inst.startTime = inst.time = startTime;
    inst.evaluated = false;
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
    inst.modelStale = true;  // build the Model from the final parameters (DESIGN §2)
    refreshModel(inst);
    inst.mode = Mode::Event;
    return fmi2OK;
  });
}

fmi2Status fmi2Terminate(fmi2Component c) {
  return guarded(c, "fmi2Terminate", [&](Instance& inst) {
    requireMode(inst, "fmi2Terminate", {Mode::Event, Mode::ContinuousTime});
    inst.mode = Mode::Terminated;
    return fmi2OK;
  });
}

fmi2Status fmi2Reset(fmi2Component c) {
  return guarded(c, "fmi2Reset", [&](Instance& inst) {
    inst.spacecraft = inst.initialSpacecraft;
    inst.modelStale = true;
    refreshModel(inst);
    inst.x = inst.model->initialState();
    inst.inputs = Inputs{};
    inst.time = inst.startTime = 0;
    inst.pendingEvent = 0;
    inst.processedEvent = -1;
    inst.mode = Mode::Instantiated;
    return fmi2OK;
  });
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
  return guarded(c, "fmi2GetReal", [&](Instance& inst) {
    requireMode(inst, "fmi2GetReal",
                {Mode::Instantiated, Mode::Initialization, Mode::Event, Mode::ContinuousTime, Mode::Terminated});
    for (size_t i = 0; i < nvr; ++i) value[i] = getValue(inst, variableAt(inst, vr[i]));
    return fmi2OK;
  });
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
  return guarded(c, "fmi2SetReal", [&](Instance& inst) {
    requireMode(inst, "fmi2SetReal", {Mode::Instantiated, Mode::Initialization, Mode::Event, Mode::ContinuousTime});
    for (size_t i = 0; i < nvr; ++i) setValue(inst, variableAt(inst, vr[i]), value[i]);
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
    auto* s = state && *state ? static_cast<Snapshot*>(*state) : new Snapshot;
    *s = Snapshot{inst.mode, inst.time, inst.startTime, inst.pendingEvent, inst.processedEvent, inst.x, inst.inputs,
                  parameterValues(inst)};
    *state = s;
    return fmi2OK;
  });
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state) {
  return guarded(c, "fmi2SetFMUstate", [&](Instance& inst) {
    if (!state) throw FmiError("the FMU state is null");
    restore(inst, *static_cast<Snapshot*>(state));
    refreshModel(inst);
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

// Serialized layout: doubles [mode, time, startTime, pendingEvent, processedEvent, size(x), x..., inputs(6), size(p), p...].
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t* size) {
  return guarded(c, "fmi2SerializedFMUstateSize", [&](Instance&) {
    if (!state) throw FmiError("the FMU state is null");
    const auto* s = static_cast<Snapshot*>(state);
    *size = sizeof(double) * (6 + s->x.size() + 6 + 1 + s->parameters.size());
    return fmi2OK;
  });
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte bytes[], size_t size) {
  return guarded(c, "fmi2SerializeFMUstate", [&](Instance& inst) {
    size_t needed = 0;
    if (fmi2SerializedFMUstateSize(c, state, &needed) != fmi2OK) return fmi2Error;
    if (size < needed) throw FmiError("buffer of " + std::to_string(size) + " bytes is too small (need " + std::to_string(needed) + ")");
    const auto* s = static_cast<Snapshot*>(state);
    std::vector<double> v{static_cast<double>(s->mode), s->time, s->startTime, s->pendingEvent, s->processedEvent,
                          static_cast<double>(s->x.size())};
    v.insert(v.end(), s->x.data(), s->x.data() + s->x.size());
    for (int i = 0; i < 3; ++i) v.push_back(s->inputs.generalizedTorque(i));
    for (int i = 0; i < 3; ++i) v.push_back(s->inputs.bodyTorque(i));
    v.push_back(static_cast<double>(s->parameters.size()));
    v.insert(v.end(), s->parameters.begin(), s->parameters.end());
    std::memcpy(bytes, v.data(), needed);
    (void)inst;
    return fmi2OK;
  });
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte bytes[], size_t size, fmi2FMUstate* state) {
  return guarded(c, "fmi2DeSerializeFMUstate", [&](Instance& inst) {
    const size_t count = size / sizeof(double);
    std::vector<double> v(count);
    std::memcpy(v.data(), bytes, count * sizeof(double));
    auto at = [&](size_t i) {
      if (i >= count) throw FmiError("serialized FMU state is truncated");
      return v[i];
    };
    const auto nx = static_cast<size_t>(at(5));
    if (nx != static_cast<size_t>(inst.x.size())) throw FmiError("serialized FMU state belongs to another model");
    auto s = std::make_unique<Snapshot>();
    s->mode = static_cast<Mode>(static_cast<int>(at(0)));
    s->time = at(1);
    s->startTime = at(2);
    s->pendingEvent = at(3);
    s->processedEvent = at(4);
    s->x.resize(nx);
    for (size_t i = 0; i < nx; ++i) s->x(i) = at(6 + i);
    for (int i = 0; i < 3; ++i) s->inputs.generalizedTorque(i) = at(6 + nx + i);
    for (int i = 0; i < 3; ++i) s->inputs.bodyTorque(i) = at(9 + nx + i);
    const auto np = static_cast<size_t>(at(12 + nx));
    for (size_t i = 0; i < np; ++i) s->parameters.push_back(at(13 + nx + i));
    if (state && *state) delete static_cast<Snapshot*>(*state);
    *state = s.release();
    return fmi2OK;
  });
}

// Exact (automatic differentiation, model/linearization.hpp) derivatives of
// state derivatives and outputs along a direction in the states and inputs.
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
                                        const fmi2ValueReference vKnown_ref[], size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[]) {
  return guarded(c, "fmi2GetDirectionalDerivative", [&](Instance& inst) {
    requireMode(inst, "fmi2GetDirectionalDerivative",
                {Mode::Initialization, Mode::Event, Mode::ContinuousTime, Mode::Terminated});
    for (size_t i = 0; i < nUnknown; ++i) {
      const Variable& v = variableAt(inst, vUnknown_ref[i]);
      if (v.binding != Binding::Derivative && v.binding != Binding::Output)
        throw FmiError("unknown " + v.name + " (" + v.causality + ") is neither a state derivative nor an output");
    }
    evaluateModel(inst);  // reports a failure of the equations of motion at this point
    const Model& model = *inst.model;
    if (!inst.tangent) inst.tangent = std::make_unique<TangentModel>(model);
    inst.stateSeed.setZero(inst.x.size());
    Inputs inputSeed;
    for (size_t i = 0; i < nKnown; ++i) {
      const Variable& v = variableAt(inst, vKnown_ref[i]);
      if (v.binding == Binding::State) inst.stateSeed(v.index) += dvKnown[i];
      else if (v.binding == Binding::Input && v.index < 3) inputSeed.generalizedTorque(v.index) += dvKnown[i];
      else if (v.binding == Binding::Input) inputSeed.bodyTorque(v.index - 3) += dvKnown[i];
      else throw FmiError("known " + v.name + " (" + v.causality + ") is neither a state nor an input");
    }
    if (!inst.tangent->directional(model, evaluationTime(inst), inst.x, inst.inputs, inst.stateSeed, inputSeed))
      throw FmiError("the directional derivative of the equations of motion is not finite");
    for (size_t i = 0; i < nUnknown; ++i) {
      const Variable& v = variableAt(inst, vUnknown_ref[i]);
      dvUnknown[i] = v.binding == Binding::Derivative ? inst.tangent->stateDerivative()(v.index)
                                                      : inst.tangent->output(model, v);
    }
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
    refreshModel(inst);
    const int n = inst.model->coordinateCount();
    const double t = inst.time - inst.startTime;
    // A constant-rate deployment starts or stops now: its impulse changes the rates.
    const bool jumped = std::abs(t - inst.pendingEvent) <= 1e-9 * std::max(1.0, std::abs(t)) &&
                        applyDeploymentImpulse(*inst.model, *inst.data, t, inst.x.head(n), inst.x.tail(n));
    if (jumped) {
      inst.evaluated = false;
      inst.processedEvent = t;
    }
    inst.pendingEvent = nextDeploymentEvent(*inst.model, t + 1e-9 * std::max(1.0, std::abs(t)));
    info->newDiscreteStatesNeeded = fmi2False;
    info->terminateSimulation = fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False;
    info->valuesOfContinuousStatesChanged = jumped ? fmi2True : fmi2False;
    info->nextEventTimeDefined = std::isfinite(inst.pendingEvent) ? fmi2True : fmi2False;
    info->nextEventTime = std::isfinite(inst.pendingEvent) ? inst.pendingEvent + inst.startTime : 0.0;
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
    inst.time = time;
    inst.evaluated = false;
    return fmi2OK;
  });
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
  return guarded(c, "fmi2SetContinuousStates", [&](Instance& inst) {
    requireMode(inst, "fmi2SetContinuousStates", {Mode::ContinuousTime});
    if (nx != static_cast<size_t>(inst.x.size()))
      throw FmiError("expected " + std::to_string(inst.x.size()) + " states (got " + std::to_string(nx) + ")");
    for (size_t i = 0; i < nx; ++i) {
      if (!std::isfinite(x[i])) throw FmiError("state " + std::to_string(i) + " is not finite");
      inst.x(i) = x[i];
    }
    inst.evaluated = false;
    return fmi2OK;
  });
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx) {
  return guarded(c, "fmi2GetDerivatives", [&](Instance& inst) {
    requireMode(inst, "fmi2GetDerivatives", {Mode::Initialization, Mode::Event, Mode::ContinuousTime, Mode::Terminated});
    if (nx != static_cast<size_t>(inst.x.size()))
      throw FmiError("expected " + std::to_string(inst.x.size()) + " derivatives (got " + std::to_string(nx) + ")");
    evaluateModel(inst);
    const int n = inst.model->coordinateCount();
    for (int i = 0; i < n; ++i) {
      derivatives[i] = inst.x(n + i);
      derivatives[n + i] = inst.data->qdd(i);
    }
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
    if (nx != static_cast<size_t>(inst.x.size()))
      throw FmiError("expected " + std::to_string(inst.x.size()) + " states (got " + std::to_string(nx) + ")");
    for (size_t i = 0; i < nx; ++i) x[i] = inst.x(i);
    return fmi2OK;
  });
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real nominals[], size_t nx) {
  return guarded(c, "fmi2GetNominalsOfContinuousStates", [&](Instance& inst) {
    if (nx != static_cast<size_t>(inst.x.size()))
      throw FmiError("expected " + std::to_string(inst.x.size()) + " nominals (got " + std::to_string(nx) + ")");
    size_t i = 0;
    for (const Variable& v : inst.variables->all())
      if (v.binding == Binding::State) nominals[i++] = v.nominal;
    return fmi2OK;
  });
}

}  // extern "C"
