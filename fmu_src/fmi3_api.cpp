// FMI 3.0 Model Exchange and Co-Simulation entry points over the same
// Component (component.hpp) and variable table as FMI 2 (fmi2_api.cpp), the
// same FMU state layer (fmu_state.hpp) and argument checks (fmi_common.hpp),
// and for Co-Simulation the same step driver (cosimulation.hpp). Only this
// file sees an fmi3* type. Every entry point checks its pointers and sizes,
// catches every exception and answers fmi3Error with a logged message naming
// the function and the argument (DESIGN §2).
//
// The models have Float64 variables only, no clocks, no event indicators and
// no structural parameters: the other types' getters and setters, the clock
// functions and configuration mode answer fmi3Error for any variable.
// Co-Simulation runs without event mode (hasEventMode="false"): time events
// are met inside fmi3DoStep.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "component.hpp"
#include "cosimulation.hpp"
#include "fmi3Functions.h"
#include "fmi_common.hpp"
#include "fmu_state.hpp"

namespace {

using namespace orbiflex;

// Event and ContinuousTime are Model Exchange's, Step Co-Simulation's.
enum class Mode { Instantiated, Initialization, Event, ContinuousTime, Step, Terminated };
constexpr auto kModeCount = static_cast<std::uint32_t>(Mode::Terminated) + 1;

const char* modeName(Mode m) {
  switch (m) {
    case Mode::Instantiated: return "Instantiated";
    case Mode::Initialization: return "Initialization Mode";
    case Mode::Event: return "Event Mode";
    case Mode::ContinuousTime: return "Continuous-Time Mode";
    case Mode::Step: return "Step Mode";
    default: return "Terminated";
  }
}

struct Instance {
  std::string name;
  fmi3InstanceEnvironment environment = nullptr;
  fmi3LogMessageCallback logMessage = nullptr;
  bool loggingOn = false;
  std::vector<std::string> categories;  // fmi3SetDebugLogging's; empty: all
  Mode mode = Mode::Instantiated;
  std::unique_ptr<Component> component;
  std::string token;                            // modelToken(): the instantiationToken
  std::unique_ptr<CoSimulation> cosimulation;   // Co-Simulation instances only
  bool toleranceDefined = false;
  double tolerance = 0, stopTime = std::numeric_limits<double>::infinity();

  void log(fmi3Status status, const char* category, const std::string& message) const {
    if (!logMessage || !(loggingOn || status >= fmi3Warning)) return;
    if (status < fmi3Warning && !categories.empty() &&
        std::find(categories.begin(), categories.end(), category) == categories.end())
      return;
    logMessage(environment, status, category, message.c_str());
  }
};

void requireMode(const Instance& c, const std::string& function, std::initializer_list<Mode> allowed) {
  for (Mode m : allowed)
    if (c.mode == m) return;
  throw FmiError(function + " is not allowed in " + modeName(c.mode));
}

CoSimulation& cosimulation(const Instance& c, const char* function) {
  if (!c.cosimulation) throw FmiError(std::string(function) + " is a Co-Simulation function (the instance is Model Exchange)");
  return *c.cosimulation;
}

void requireModelExchange(const Instance& c, const char* function) {
  if (c.cosimulation) throw FmiError(std::string(function) + " is a Model Exchange function (the instance is Co-Simulation)");
}

// The experiment's tolerance when fmi3EnterInitializationMode defined one, else solver.tolerance.
void configureSolver(Instance& c) {
  const SolverSettings settings = c.component->solverSettings();
  c.cosimulation->configure(c.toleranceDefined ? c.tolerance : settings.tolerance, settings.maxStep);
}

FmuState& stateOf(const Instance& c, fmi3FMUState state, const char* argument) {
  FmuState& s = importedState(state, c.token, *c.component, kModeCount, argument);
  const auto m = static_cast<Mode>(s.mode);
  const bool meOnly = m == Mode::Event || m == Mode::ContinuousTime;
  if (c.cosimulation ? meOnly : m == Mode::Step)
    throw FmiError(std::string(argument) + " is refused: it was taken in " + modeName(m) +
                   ", which this instance's interface does not have");
  return s;
}

// fmi3SetFloat64 of one variable: states before initialization ends, tunable parameters in
// Instantiated, Initialization, Event and Step Mode, inputs always.
void setValue(Instance& c, const Variable& v, double value) {
  const std::string function = "fmi3SetFloat64(" + v.name + ")";
  if (v.binding == Binding::State) requireMode(c, function, {Mode::Instantiated, Mode::Initialization});
  else if (v.binding == Binding::Parameter || v.binding == Binding::Solver)
    requireMode(c, function, {Mode::Instantiated, Mode::Initialization, Mode::Event, Mode::Step});
  else if (v.binding != Binding::Input) throw FmiError(v.name + " (" + v.causality + ") cannot be set");
  c.component->set(v, value);
}

// Runs body, turning any exception into fmi3Error with a logged message, and a component's
// warning into fmi3Warning.
template <class F>
fmi3Status guarded(fmi3Instance instance, const char* function, F&& body) {
  if (!instance) return fmi3Error;
  auto* c = static_cast<Instance*>(instance);
  try {
    fmi3Status status = body(*c);
    if (const std::string warning = c->component->takeWarning(); !warning.empty()) {
      c->log(fmi3Warning, "logStatusWarning", std::string(function) + ": " + warning);
      status = std::max(status, fmi3Warning);
    }
    return status;
  } catch (const std::exception& e) {
    c->log(fmi3Error, "logStatusError", std::string(function) + ": " + e.what());
  } catch (...) {
    c->log(fmi3Error, "logStatusError", std::string(function) + ": unknown error");
  }
  return fmi3Error;
}

// The models have Float64 variables only: any reference to another type is an error.
fmi3Status noVariablesOfType(fmi3Instance instance, const char* function, const char* type, size_t nvr) {
  return guarded(instance, function, [&](Instance&) {
    if (nvr > 0) throw FmiError(std::string("the model has no ") + type + " variables");
    return fmi3OK;
  });
}

// What the models do not have (clocks, configuration mode, adjoint derivatives, …).
fmi3Status unsupported(fmi3Instance instance, const char* function, const char* why) {
  return guarded(instance, function, [&](Instance&) -> fmi3Status { throw FmiError(why); });
}

fmi3Instance instantiate(fmi3String instanceName, fmi3String token, fmi3String resourcePath, fmi3Boolean loggingOn,
                         fmi3InstanceEnvironment environment, fmi3LogMessageCallback logMessage, bool coSimulation,
                         const char* function) {
  auto inst = std::make_unique<Instance>();
  inst->name = instanceName ? instanceName : "orbiflex";
  inst->environment = environment;
  inst->logMessage = logMessage;
  inst->loggingOn = loggingOn;
  try {
    inst->component = identifiedComponent(resourcePath, "resourcePath", token, "instantiationToken", inst->token);
    if (coSimulation) inst->cosimulation = std::make_unique<CoSimulation>(*inst->component);
    inst->log(fmi3OK, "logAll", "instantiated " + inst->component->info().name + " with " +
                                    std::to_string(inst->component->stateCount()) + " continuous states");
    return inst.release();
  } catch (const std::exception& e) {
    inst->log(fmi3Error, "logStatusError", std::string(function) + ": " + e.what());
  } catch (...) {
    inst->log(fmi3Error, "logStatusError", std::string(function) + ": unknown error");
  }
  return nullptr;
}

}  // namespace

extern "C" {

const char* fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance c, fmi3Boolean loggingOn, size_t nCategories, const fmi3String categories[]) {
  return guarded(c, "fmi3SetDebugLogging", [&](Instance& inst) {
    requireArray(categories, "categories", nCategories, "nCategories");
    std::vector<std::string> chosen;
    for (size_t i = 0; i < nCategories; ++i) {
      requirePointer(categories[i], "categories[i]");
      requireLogCategory(categories[i]);
      chosen.emplace_back(categories[i]);
    }
    inst.loggingOn = loggingOn;
    inst.categories = chosen;
    return fmi3OK;
  });
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean, fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment environment, fmi3LogMessageCallback logMessage) {
  return instantiate(instanceName, instantiationToken, resourcePath, loggingOn, environment, logMessage, false,
                     "fmi3InstantiateModelExchange");
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean, fmi3Boolean loggingOn,
                                         fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference[], size_t nRequiredIntermediateVariables,
                                         fmi3InstanceEnvironment environment, fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback) {
  if (eventModeUsed || earlyReturnAllowed || nRequiredIntermediateVariables > 0) {
    if (logMessage)
      logMessage(environment, fmi3Error, "logStatusError",
                 "fmi3InstantiateCoSimulation: eventModeUsed, earlyReturnAllowed and intermediate variables are not "
                 "supported (hasEventMode=\"false\", mightReturnEarlyFromDoStep=\"false\")");
    return nullptr;
  }
  return instantiate(instanceName, instantiationToken, resourcePath, loggingOn, environment, logMessage, true,
                     "fmi3InstantiateCoSimulation");
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String, fmi3String, fmi3String, fmi3Boolean, fmi3Boolean,
                                               fmi3InstanceEnvironment environment, fmi3LogMessageCallback logMessage,
                                               fmi3ClockUpdateCallback, fmi3LockPreemptionCallback,
                                               fmi3UnlockPreemptionCallback) {
  if (logMessage)
    logMessage(environment, fmi3Error, "logStatusError",
               "fmi3InstantiateScheduledExecution: the FMU supports Model Exchange and Co-Simulation only");
  return nullptr;
}

void fmi3FreeInstance(fmi3Instance c) { delete static_cast<Instance*>(c); }

fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
  return guarded(c, "fmi3EnterInitializationMode", [&](Instance& inst) {
    requireMode(inst, "fmi3EnterInitializationMode", {Mode::Instantiated});
    checkExperiment(toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime);
    inst.component->setStartTime(startTime);
    inst.toleranceDefined = toleranceDefined;
    inst.tolerance = tolerance;
    inst.stopTime = stopTimeDefined ? stopTime : std::numeric_limits<double>::infinity();
    inst.mode = Mode::Initialization;
    return fmi3OK;
  });
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance c) {
  return guarded(c, "fmi3ExitInitializationMode", [&](Instance& inst) {
    requireMode(inst, "fmi3ExitInitializationMode", {Mode::Initialization});
    inst.component->exitInitialization();
    inst.mode = Mode::Event;
    if (inst.cosimulation) {
      configureSolver(inst);
      inst.cosimulation->start();
      inst.mode = Mode::Step;
      inst.log(fmi3OK, "logAll", "Co-Simulation with " + inst.cosimulation->solverName());
    }
    return fmi3OK;
  });
}

fmi3Status fmi3EnterEventMode(fmi3Instance c) {
  return guarded(c, "fmi3EnterEventMode", [&](Instance& inst) {
    requireModelExchange(inst, "fmi3EnterEventMode");
    requireMode(inst, "fmi3EnterEventMode", {Mode::Event, Mode::ContinuousTime});
    inst.mode = Mode::Event;
    return fmi3OK;
  });
}

fmi3Status fmi3Terminate(fmi3Instance c) {
  return guarded(c, "fmi3Terminate", [&](Instance& inst) {
    requireMode(inst, "fmi3Terminate", {Mode::Event, Mode::ContinuousTime, Mode::Step});
    inst.mode = Mode::Terminated;
    return fmi3OK;
  });
}

fmi3Status fmi3Reset(fmi3Instance c) {
  return guarded(c, "fmi3Reset", [&](Instance& inst) {
    inst.component->reset();
    if (inst.cosimulation) inst.cosimulation->invalidate();
    inst.toleranceDefined = false;
    inst.stopTime = std::numeric_limits<double>::infinity();
    inst.mode = Mode::Instantiated;
    return fmi3OK;
  });
}

fmi3Status fmi3GetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 values[],
                          size_t nValues) {
  return guarded(c, "fmi3GetFloat64", [&](Instance& inst) {
    requireArray(vr, "valueReferences", nvr, "nValueReferences");
    requireArray(values, "values", nValues, "nValues");
    if (nValues != nvr)
      throw FmiError("nValues = " + std::to_string(nValues) + " differs from nValueReferences = " + std::to_string(nvr) +
                     " (every variable is a scalar)");
    for (size_t i = 0; i < nvr; ++i) values[i] = inst.component->get(variableAt(*inst.component, vr[i]));
    return fmi3OK;
  });
}

fmi3Status fmi3SetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3Float64 values[],
                          size_t nValues) {
  return guarded(c, "fmi3SetFloat64", [&](Instance& inst) {
    requireMode(inst, "fmi3SetFloat64",
                {Mode::Instantiated, Mode::Initialization, Mode::Event, Mode::ContinuousTime, Mode::Step});
    requireArray(vr, "valueReferences", nvr, "nValueReferences");
    requireArray(values, "values", nValues, "nValues");
    if (nValues != nvr)
      throw FmiError("nValues = " + std::to_string(nValues) + " differs from nValueReferences = " + std::to_string(nvr) +
                     " (every variable is a scalar)");
    bool parameterSet = false;
    for (size_t i = 0; i < nvr; ++i) {
      const Variable& v = variableAt(*inst.component, vr[i]);
      setValue(inst, v, values[i]);
      parameterSet = parameterSet || v.binding == Binding::Parameter || v.binding == Binding::Solver;
    }
    // A parameter changes the model or the solver: restart it (an input change the driver sees itself).
    if (inst.mode == Mode::Step && parameterSet) configureSolver(inst);
    return fmi3OK;
  });
}

#define ORBIFLEX_NO_VARIABLES(Type, CType)                                                                      \
  fmi3Status fmi3Get##Type(fmi3Instance c, const fmi3ValueReference[], size_t nvr, CType[], size_t) {          \
    return noVariablesOfType(c, "fmi3Get" #Type, #Type, nvr);                                                  \
  }                                                                                                            \
  fmi3Status fmi3Set##Type(fmi3Instance c, const fmi3ValueReference[], size_t nvr, const CType[], size_t) {    \
    return noVariablesOfType(c, "fmi3Set" #Type, #Type, nvr);                                                  \
  }
ORBIFLEX_NO_VARIABLES(Float32, fmi3Float32)
ORBIFLEX_NO_VARIABLES(Int8, fmi3Int8)
ORBIFLEX_NO_VARIABLES(UInt8, fmi3UInt8)
ORBIFLEX_NO_VARIABLES(Int16, fmi3Int16)
ORBIFLEX_NO_VARIABLES(UInt16, fmi3UInt16)
ORBIFLEX_NO_VARIABLES(Int32, fmi3Int32)
ORBIFLEX_NO_VARIABLES(UInt32, fmi3UInt32)
ORBIFLEX_NO_VARIABLES(Int64, fmi3Int64)
ORBIFLEX_NO_VARIABLES(UInt64, fmi3UInt64)
ORBIFLEX_NO_VARIABLES(Boolean, fmi3Boolean)
ORBIFLEX_NO_VARIABLES(String, fmi3String)
#undef ORBIFLEX_NO_VARIABLES

fmi3Status fmi3GetBinary(fmi3Instance c, const fmi3ValueReference[], size_t nvr, size_t[], fmi3Binary[], size_t) {
  return noVariablesOfType(c, "fmi3GetBinary", "Binary", nvr);
}
fmi3Status fmi3SetBinary(fmi3Instance c, const fmi3ValueReference[], size_t nvr, const size_t[], const fmi3Binary[],
                         size_t) {
  return noVariablesOfType(c, "fmi3SetBinary", "Binary", nvr);
}
fmi3Status fmi3GetClock(fmi3Instance c, const fmi3ValueReference[], size_t nvr, fmi3Clock[]) {
  return noVariablesOfType(c, "fmi3GetClock", "Clock", nvr);
}
fmi3Status fmi3SetClock(fmi3Instance c, const fmi3ValueReference[], size_t nvr, const fmi3Clock[]) {
  return noVariablesOfType(c, "fmi3SetClock", "Clock", nvr);
}
fmi3Status fmi3GetIntervalDecimal(fmi3Instance c, const fmi3ValueReference[], size_t nvr, fmi3Float64[],
                                  fmi3IntervalQualifier[]) {
  return noVariablesOfType(c, "fmi3GetIntervalDecimal", "Clock", nvr);
}
fmi3Status fmi3GetIntervalFraction(fmi3Instance c, const fmi3ValueReference[], size_t nvr, fmi3UInt64[], fmi3UInt64[],
                                   fmi3IntervalQualifier[]) {
  return noVariablesOfType(c, "fmi3GetIntervalFraction", "Clock", nvr);
}
fmi3Status fmi3GetShiftDecimal(fmi3Instance c, const fmi3ValueReference[], size_t nvr, fmi3Float64[]) {
  return noVariablesOfType(c, "fmi3GetShiftDecimal", "Clock", nvr);
}
fmi3Status fmi3GetShiftFraction(fmi3Instance c, const fmi3ValueReference[], size_t nvr, fmi3UInt64[], fmi3UInt64[]) {
  return noVariablesOfType(c, "fmi3GetShiftFraction", "Clock", nvr);
}
fmi3Status fmi3SetIntervalDecimal(fmi3Instance c, const fmi3ValueReference[], size_t nvr, const fmi3Float64[]) {
  return noVariablesOfType(c, "fmi3SetIntervalDecimal", "Clock", nvr);
}
fmi3Status fmi3SetIntervalFraction(fmi3Instance c, const fmi3ValueReference[], size_t nvr, const fmi3UInt64[],
                                   const fmi3UInt64[]) {
  return noVariablesOfType(c, "fmi3SetIntervalFraction", "Clock", nvr);
}
fmi3Status fmi3SetShiftDecimal(fmi3Instance c, const fmi3ValueReference[], size_t nvr, const fmi3Float64[]) {
  return noVariablesOfType(c, "fmi3SetShiftDecimal", "Clock", nvr);
}
fmi3Status fmi3SetShiftFraction(fmi3Instance c, const fmi3ValueReference[], size_t nvr, const fmi3UInt64[],
                                const fmi3UInt64[]) {
  return noVariablesOfType(c, "fmi3SetShiftFraction", "Clock", nvr);
}

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance c, fmi3ValueReference, size_t*) {
  return unsupported(c, "fmi3GetNumberOfVariableDependencies",
                     "the dependencies are those of <ModelStructure> (providesPerElementDependencies=\"false\")");
}
fmi3Status fmi3GetVariableDependencies(fmi3Instance c, fmi3ValueReference, size_t[], fmi3ValueReference[], size_t[],
                                       fmi3DependencyKind[], size_t) {
  return unsupported(c, "fmi3GetVariableDependencies",
                     "the dependencies are those of <ModelStructure> (providesPerElementDependencies=\"false\")");
}
fmi3Status fmi3GetAdjointDerivative(fmi3Instance c, const fmi3ValueReference[], size_t, const fmi3ValueReference[],
                                    size_t, const fmi3Float64[], size_t, fmi3Float64[], size_t) {
  return unsupported(c, "fmi3GetAdjointDerivative", "the FMU provides no adjoint derivatives (providesAdjointDerivatives=\"false\")");
}
fmi3Status fmi3EnterConfigurationMode(fmi3Instance c) {
  return unsupported(c, "fmi3EnterConfigurationMode", "the model has no structural parameters");
}
fmi3Status fmi3ExitConfigurationMode(fmi3Instance c) {
  return unsupported(c, "fmi3ExitConfigurationMode", "the model has no structural parameters");
}
fmi3Status fmi3ActivateModelPartition(fmi3Instance c, fmi3ValueReference, fmi3Float64) {
  return unsupported(c, "fmi3ActivateModelPartition", "the FMU has no Scheduled Execution interface");
}

fmi3Status fmi3GetFMUState(fmi3Instance c, fmi3FMUState* state) {
  return guarded(c, "fmi3GetFMUState", [&](Instance& inst) {
    requirePointer(state, "FMUState");
    FmuState snapshot = captureState(*inst.component, inst.token, static_cast<std::uint32_t>(inst.mode));
    if (*state) stateOf(inst, *state, "*FMUState") = std::move(snapshot);  // reuse the importer's earlier state
    else *state = new FmuState(std::move(snapshot));
    if (inst.cosimulation) inst.cosimulation->invalidate();  // as after a restore (cosimulation.hpp)
    return fmi3OK;
  });
}

// Refused whole (the instance unchanged) unless the state is this FMU's and every value in it
// passes the checks fmi3SetFloat64 makes (Component::restore).
fmi3Status fmi3SetFMUState(fmi3Instance c, fmi3FMUState state) {
  return guarded(c, "fmi3SetFMUState", [&](Instance& inst) {
    const FmuState& s = stateOf(inst, state, "FMUState");
    try {
      inst.component->restore(s.values);
    } catch (const std::invalid_argument& e) {
      throw FmiError(std::string("FMUState is refused: ") + e.what());
    }
    inst.mode = static_cast<Mode>(s.mode);
    if (inst.cosimulation) configureSolver(inst);  // the snapshot's solver settings; the solver restarts
    return fmi3OK;
  });
}

fmi3Status fmi3FreeFMUState(fmi3Instance c, fmi3FMUState* state) {
  return guarded(c, "fmi3FreeFMUState", [&](Instance& inst) {
    if (state && *state) {
      delete &importedState(*state, inst.token, *inst.component, kModeCount, "*FMUState");
      *state = nullptr;
    }
    return fmi3OK;
  });
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance c, fmi3FMUState state, size_t* size) {
  return guarded(c, "fmi3SerializedFMUStateSize", [&](Instance& inst) {
    const FmuState& s = importedState(state, inst.token, *inst.component, kModeCount, "FMUState");
    requirePointer(size, "size");
    *size = serializeState(s).size();
    return fmi3OK;
  });
}

fmi3Status fmi3SerializeFMUState(fmi3Instance c, fmi3FMUState state, fmi3Byte bytes[], size_t size) {
  return guarded(c, "fmi3SerializeFMUState", [&](Instance& inst) {
    const std::vector<unsigned char> data =
        serializeState(importedState(state, inst.token, *inst.component, kModeCount, "FMUState"));
    requirePointer(bytes, "serializedState");
    if (size < data.size())
      throw FmiError("argument size = " + std::to_string(size) + " is too small (the state needs " +
                     std::to_string(data.size()) + " bytes)");
    std::memcpy(bytes, data.data(), data.size());
    return fmi3OK;
  });
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance c, const fmi3Byte bytes[], size_t size, fmi3FMUState* state) {
  return guarded(c, "fmi3DeserializeFMUState", [&](Instance& inst) {
    requirePointer(bytes, "serializedState");
    requirePointer(state, "FMUState");
    auto s = std::make_unique<FmuState>();
    try {
      *s = deserializeState(bytes, size);
    } catch (const std::invalid_argument& e) {
      throw FmiError(std::string("serializedState is refused: ") + e.what());
    }
    stateOf(inst, s.get(), "serializedState");
    if (*state) stateOf(inst, *state, "*FMUState") = std::move(*s);
    else *state = s.release();
    return fmi3OK;
  });
}

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance c, const fmi3ValueReference unknownRefs[], size_t nUnknowns,
                                        const fmi3ValueReference knownRefs[], size_t nKnowns, const fmi3Float64 seed[],
                                        size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) {
  return guarded(c, "fmi3GetDirectionalDerivative", [&](Instance& inst) {
    requireMode(inst, "fmi3GetDirectionalDerivative",
                {Mode::Initialization, Mode::Event, Mode::ContinuousTime, Mode::Step, Mode::Terminated});
    requireArray(unknownRefs, "unknowns", nUnknowns, "nUnknowns");
    requireArray(knownRefs, "knowns", nKnowns, "nKnowns");
    requireArray(seed, "seed", nSeed, "nSeed");
    requireArray(sensitivity, "sensitivity", nSensitivity, "nSensitivity");
    if (nSeed != nKnowns) throw FmiError("nSeed = " + std::to_string(nSeed) + " differs from nKnowns = " + std::to_string(nKnowns));
    if (nSensitivity != nUnknowns)
      throw FmiError("nSensitivity = " + std::to_string(nSensitivity) + " differs from nUnknowns = " + std::to_string(nUnknowns));
    std::vector<const Variable*> unknowns, knowns;
    directionalVariables(*inst.component, unknownRefs, nUnknowns, knownRefs, nKnowns, seed, unknowns, knowns);
    inst.component->directionalDerivative(unknowns, knowns, seed, sensitivity);
    return fmi3OK;
  });
}

fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance c) {
  return guarded(c, "fmi3EvaluateDiscreteStates", [&](Instance&) { return fmi3OK; });  // no discrete states
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance c, fmi3Boolean* discreteStatesNeedUpdate, fmi3Boolean* terminateSimulation,
                                    fmi3Boolean* nominalsOfContinuousStatesChanged,
                                    fmi3Boolean* valuesOfContinuousStatesChanged, fmi3Boolean* nextEventTimeDefined,
                                    fmi3Float64* nextEventTime) {
  return guarded(c, "fmi3UpdateDiscreteStates", [&](Instance& inst) {
    requireModelExchange(inst, "fmi3UpdateDiscreteStates");
    requireMode(inst, "fmi3UpdateDiscreteStates", {Mode::Event});
    requirePointer(discreteStatesNeedUpdate, "discreteStatesNeedUpdate");
    requirePointer(terminateSimulation, "terminateSimulation");
    requirePointer(nominalsOfContinuousStatesChanged, "nominalsOfContinuousStatesChanged");
    requirePointer(valuesOfContinuousStatesChanged, "valuesOfContinuousStatesChanged");
    requirePointer(nextEventTimeDefined, "nextEventTimeDefined");
    requirePointer(nextEventTime, "nextEventTime");
    const EventUpdate update = inst.component->newDiscreteStates();
    *discreteStatesNeedUpdate = false;
    *terminateSimulation = false;
    *nominalsOfContinuousStatesChanged = false;
    *valuesOfContinuousStatesChanged = update.statesChanged;
    *nextEventTimeDefined = std::isfinite(update.nextEventTime);
    *nextEventTime = std::isfinite(update.nextEventTime) ? update.nextEventTime + inst.component->startTime() : 0.0;
    return fmi3OK;
  });
}

// ---- Model Exchange

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance c) {
  return guarded(c, "fmi3EnterContinuousTimeMode", [&](Instance& inst) {
    requireModelExchange(inst, "fmi3EnterContinuousTimeMode");
    requireMode(inst, "fmi3EnterContinuousTimeMode", {Mode::Event});
    inst.mode = Mode::ContinuousTime;
    return fmi3OK;
  });
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance c, fmi3Boolean, fmi3Boolean* enterEventMode,
                                       fmi3Boolean* terminateSimulation) {
  return guarded(c, "fmi3CompletedIntegratorStep", [&](Instance& inst) {
    requireModelExchange(inst, "fmi3CompletedIntegratorStep");
    requireMode(inst, "fmi3CompletedIntegratorStep", {Mode::ContinuousTime});
    requirePointer(enterEventMode, "enterEventMode");
    requirePointer(terminateSimulation, "terminateSimulation");
    *enterEventMode = false;
    *terminateSimulation = false;
    return fmi3OK;
  });
}

fmi3Status fmi3SetTime(fmi3Instance c, fmi3Float64 time) {
  return guarded(c, "fmi3SetTime", [&](Instance& inst) {
    requireModelExchange(inst, "fmi3SetTime");
    requireMode(inst, "fmi3SetTime", {Mode::Event, Mode::ContinuousTime});
    if (!std::isfinite(time)) throw FmiError("time must be finite");
    inst.component->setTime(time);
    return fmi3OK;
  });
}

fmi3Status fmi3SetContinuousStates(fmi3Instance c, const fmi3Float64 x[], size_t nx) {
  return guarded(c, "fmi3SetContinuousStates", [&](Instance& inst) {
    requireModelExchange(inst, "fmi3SetContinuousStates");
    requireMode(inst, "fmi3SetContinuousStates", {Mode::ContinuousTime});
    requireStateCount(*inst.component, "states", nx);
    requireArray(x, "continuousStates", nx, "nContinuousStates");
    for (size_t i = 0; i < nx; ++i)
      if (!std::isfinite(x[i])) throw FmiError("state " + std::to_string(i) + " is not finite");
    inst.component->setStates(x);
    return fmi3OK;
  });
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance c, fmi3Float64 derivatives[], size_t nx) {
  return guarded(c, "fmi3GetContinuousStateDerivatives", [&](Instance& inst) {
    requireModelExchange(inst, "fmi3GetContinuousStateDerivatives");
    requireMode(inst, "fmi3GetContinuousStateDerivatives",
                {Mode::Initialization, Mode::Event, Mode::ContinuousTime, Mode::Terminated});
    requireStateCount(*inst.component, "derivatives", nx);
    requireArray(derivatives, "derivatives", nx, "nContinuousStates");
    inst.component->getDerivatives(derivatives);
    return fmi3OK;
  });
}

fmi3Status fmi3GetEventIndicators(fmi3Instance c, fmi3Float64[], size_t n) {
  return guarded(c, "fmi3GetEventIndicators", [&](Instance&) {
    if (n != 0) throw FmiError("the model has no event indicators (asked for " + std::to_string(n) + ")");
    return fmi3OK;
  });
}

fmi3Status fmi3GetContinuousStates(fmi3Instance c, fmi3Float64 x[], size_t nx) {
  return guarded(c, "fmi3GetContinuousStates", [&](Instance& inst) {
    requireModelExchange(inst, "fmi3GetContinuousStates");
    requireStateCount(*inst.component, "states", nx);
    requireArray(x, "continuousStates", nx, "nContinuousStates");
    inst.component->getStates(x);
    return fmi3OK;
  });
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance c, fmi3Float64 nominals[], size_t nx) {
  return guarded(c, "fmi3GetNominalsOfContinuousStates", [&](Instance& inst) {
    requireModelExchange(inst, "fmi3GetNominalsOfContinuousStates");
    requireStateCount(*inst.component, "nominals", nx);
    requireArray(nominals, "nominals", nx, "nContinuousStates");
    stateNominals(*inst.component, nominals);
    return fmi3OK;
  });
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance c, size_t* n) {
  return guarded(c, "fmi3GetNumberOfEventIndicators", [&](Instance&) {
    requirePointer(n, "nEventIndicators");
    *n = 0;
    return fmi3OK;
  });
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance c, size_t* n) {
  return guarded(c, "fmi3GetNumberOfContinuousStates", [&](Instance& inst) {
    requirePointer(n, "nContinuousStates");
    *n = static_cast<size_t>(inst.component->stateCount());
    return fmi3OK;
  });
}

// ---- Co-Simulation

fmi3Status fmi3EnterStepMode(fmi3Instance c) {
  return guarded(c, "fmi3EnterStepMode", [&](Instance& inst) -> fmi3Status {
    cosimulation(inst, "fmi3EnterStepMode");
    throw FmiError("the instance is in Step Mode after initialization (hasEventMode=\"false\")");
  });
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance c, const fmi3ValueReference[], size_t nvr, const fmi3Int32[],
                                    fmi3Float64[], size_t) {
  return guarded(c, "fmi3GetOutputDerivatives", [&](Instance& inst) {
    cosimulation(inst, "fmi3GetOutputDerivatives");
    if (nvr > 0) throw FmiError("the FMU provides no output derivatives (maxOutputDerivativeOrder=\"0\")");
    return fmi3OK;
  });
}

// Integrates from the current communication point by communicationStepSize (cosimulation.hpp).
// Bad arguments: fmi3Error, nothing changed. A failed integration: fmi3Discard, the instance back
// at the states and time of currentCommunicationPoint, which lastSuccessfulTime reports.
fmi3Status fmi3DoStep(fmi3Instance c, fmi3Float64 currentCommunicationPoint, fmi3Float64 communicationStepSize,
                      fmi3Boolean, fmi3Boolean* eventHandlingNeeded, fmi3Boolean* terminateSimulation,
                      fmi3Boolean* earlyReturn, fmi3Float64* lastSuccessfulTime) {
  return guarded(c, "fmi3DoStep", [&](Instance& inst) {
    CoSimulation& cs = cosimulation(inst, "fmi3DoStep");
    requireMode(inst, "fmi3DoStep", {Mode::Step});
    requirePointer(eventHandlingNeeded, "eventHandlingNeeded");
    requirePointer(terminateSimulation, "terminateSimulation");
    requirePointer(earlyReturn, "earlyReturn");
    requirePointer(lastSuccessfulTime, "lastSuccessfulTime");
    const double t = cs.time(), h = communicationStepSize;
    checkStep(t, currentCommunicationPoint, h, inst.stopTime, "fmi3EnterInitializationMode");
    *eventHandlingNeeded = false;
    *terminateSimulation = false;
    *earlyReturn = false;
    try {
      cs.doStep(currentCommunicationPoint + h - t);  // lands on the master's communication point
    } catch (const StepFailed& e) {
      *lastSuccessfulTime = cs.time();
      inst.log(fmi3Discard, "logStatusError", "fmi3DoStep from t = " + std::to_string(t) + " s by " + std::to_string(h) +
                                                  " s failed; the instance stays at t = " + std::to_string(t) + " s: " + e.what());
      return fmi3Discard;
    }
    *lastSuccessfulTime = cs.time();
    return fmi3OK;
  });
}

}  // extern "C"
