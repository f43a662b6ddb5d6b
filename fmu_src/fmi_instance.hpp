// The FMI instance that the FMI 2 and FMI 3 entry points (fmi2_api.cpp,
// fmi3_api.cpp) share, with no FMI type: the state machine, the experiment,
// get and set by value reference, events, Co-Simulation steps, FMU states and
// logging, over a Component (component.hpp) and for Co-Simulation the step
// driver (cosimulation.hpp). Each operation checks the mode it is called in
// and throws FmiError; guarded() logs it with the entry point's name and
// answers Error. The entry points keep their signatures, their version's types
// and the checks of the arguments they name (fmi_common.hpp).
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <initializer_list>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "component.hpp"
#include "cosimulation.hpp"
#include "fmi_common.hpp"

namespace orbiflex {

// fmi2Status and fmi3Status number these alike.
enum class Status { OK, Warning, Discard, Error };

// Both versions' modes: Event and ContinuousTime are Model Exchange's, Step (FMI 2's StepComplete,
// FMI 3's Step Mode) and StepFailed (FMI 2 only) Co-Simulation's. An FMU state keeps the number.
enum class Mode : std::uint32_t { Instantiated, Initialization, Event, ContinuousTime, Step, StepFailed, Terminated };
constexpr auto kModeCount = static_cast<std::uint32_t>(Mode::Terminated) + 1;

// A version's name of each mode, nullptr for a mode the version does not have.
using ModeNames = std::array<const char*, kModeCount>;

// What fmi2NewDiscreteStates and fmi3UpdateDiscreteStates report.
struct DiscreteStatesUpdate {
  bool valuesOfContinuousStatesChanged = false;
  bool nextEventTimeDefined = false;
  double nextEventTime = 0;  // s, the importer's time
};

class Instance {
 public:
  Instance(const char* instanceName, bool loggingOn, const ModeNames& modeNames);
  virtual ~Instance() = default;

  // A message to the importer's logger when logging is on (and `category` chosen), or for any
  // warning or error.
  void log(Status status, const char* category, const std::string& message) const;
  void setDebugLogging(bool on, std::size_t nCategories, const char* const categories[]);
  // The component of the resources at `location` (identifiedComponent), with the step driver for Co-Simulation.
  void createComponent(const char* location, const char* locationArgument, const char* token,
                       const char* tokenArgument, bool coSimulation);
  Component& component() const { return *component_; }

  // FmiError "<function>[(<variable>)] is not allowed in <mode>" unless the instance is in an
  // `allowed` mode. These checks run on every call (a right-hand side of Model Exchange is three
  // of them): they build no string unless they fail.
  void requireMode(const char* function, std::initializer_list<Mode> allowed, const char* variable = nullptr) const;
  CoSimulation& cosimulation(const char* function) const;
  void requireModelExchange(const char* function) const;

  // The state machine up to the end of initialization, then the end and the reset.
  void setUpExperiment(const char* function, bool toleranceDefined, double tolerance, double startTime,
                       bool stopTimeDefined, double stopTime);
  void enterInitializationMode(const char* function);
  void exitInitializationMode(const char* function);
  void terminate(const char* function);
  void logSolverCounters() const;
  void reset();

  // Values by value reference (checked arrays of n entries).
  void getValues(const std::uint32_t vr[], std::size_t n, double values[]) const;
  void setValues(const char* function, const std::uint32_t vr[], std::size_t n, const double values[]);
  void directionalDerivative(const char* function, const std::uint32_t unknownRefs[], std::size_t nUnknowns,
                             const std::uint32_t knownRefs[], std::size_t nKnowns, const double seed[],
                             double sensitivity[]) const;

  // Model Exchange: events and the continuous states (checked arrays of nx entries).
  void enterEventMode(const char* function);
  DiscreteStatesUpdate updateDiscreteStates(const char* function);
  void enterContinuousTimeMode(const char* function);
  void completedIntegratorStep(const char* function) const;
  void setTime(const char* function, double time);
  void setContinuousStates(const char* function, const double x[], std::size_t nx);
  void getDerivatives(const char* function, double derivatives[], std::size_t nx) const;
  void getContinuousStates(double x[], std::size_t nx) const;
  void getNominals(double nominals[], std::size_t nx) const;

  // Co-Simulation: a step from currentCommunicationPoint (the instance's time) by h within the
  // stop time that `setBy` gave. A failed integration logs why, leaves the instance at the states
  // and time of currentCommunicationPoint in `failedMode` and answers Discard.
  Status doStep(const char* function, const char* setBy, double currentCommunicationPoint, double h, Mode failedMode);
  void noOutputDerivatives(const char* function, std::size_t nvr) const;

  // FMU states (fmu_state.hpp), the importer's handles `void*`; `argument` is the version's name
  // of the handle (FMUstate, FMUState).
  void getFMUState(const char* argument, void** state);
  void setFMUState(const char* argument, void* state);
  void freeFMUState(const char* argument, void** state) const;
  void serializedFMUStateSize(const char* argument, void* state, std::size_t* size) const;
  void serializeFMUState(const char* argument, void* state, void* bytes, std::size_t size) const;
  void deserializeFMUState(const char* argument, const void* bytes, std::size_t size, void** state) const;

 protected:
  // Hands a message that passed log()'s filter to the importer's logger, if it gave one.
  virtual void emit(Status status, const char* category, const std::string& message) const = 0;
  const std::string& name() const { return name_; }

 private:
  const char* modeName(Mode m) const;
  // The experiment's tolerance when one was defined, else solver.tolerance, and solver.max_step.
  void configureSolver();
  void setValue(const char* function, const Variable& v, double value);
  FmuState& stateOf(void* state, const std::string& argument) const;
  // A snapshot's mode must be one of this version's and of this instance's interface (ME or CS).
  void requireModeFits(const FmuState& s, const char* argument) const;

  std::string name_;
  const ModeNames& modeNames_;
  bool loggingOn_;
  std::vector<std::string> categories_;  // SetDebugLogging's; empty: all
  Mode mode_ = Mode::Instantiated;
  std::unique_ptr<Component> component_;
  std::string token_;                          // modelToken(): the GUID or instantiationToken
  std::unique_ptr<CoSimulation> cosimulation_;  // Co-Simulation instances only
  bool toleranceDefined_ = false;              // the experiment's tolerance and stop time (+inf when not defined)
  double tolerance_ = 0, stopTime_ = std::numeric_limits<double>::infinity();
};

// The instance `instance` once it has its component, else nullptr with the error logged as `function`'s.
Instance* instantiated(std::unique_ptr<Instance> instance, const char* function, const char* location,
                       const char* locationArgument, const char* token, const char* tokenArgument, bool coSimulation);

// Runs body (returning nothing or a Status) on the instance behind `handle`, turning any exception
// into Error with a logged message and a component's warning into Warning, as `function`'s.
template <class F>
Status guarded(void* handle, const char* function, F&& body) {
  if (!handle) return Status::Error;
  auto& c = *static_cast<Instance*>(handle);
  try {
    Status status = Status::OK;
    if constexpr (std::is_void_v<decltype(body(c))>) body(c);
    else status = body(c);
    if (const std::string warning = c.component().takeWarning(); !warning.empty()) {
      c.log(Status::Warning, "logStatusWarning", std::string(function) + ": " + warning);
      if (status < Status::Warning) status = Status::Warning;
    }
    return status;
  } catch (const std::exception& e) {
    c.log(Status::Error, "logStatusError", std::string(function) + ": " + e.what());
  } catch (...) {
    c.log(Status::Error, "logStatusError", std::string(function) + ": unknown error");
  }
  return Status::Error;
}

// An entry point for variables of a type the models do not have: any reference is an error.
inline Status noVariablesOfType(void* handle, const char* function, const char* type, std::size_t nvr) {
  return guarded(handle, function, [&](Instance&) {
    if (nvr > 0) throw FmiError(std::string("the model has no ") + type + " variables");
  });
}

}  // namespace orbiflex
