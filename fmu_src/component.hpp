// What an FMU's model is to the FMI layer (fmi2_api.cpp): a component with
// a variable table, continuous states, time and time events. The spacecraft
// (plant.hpp) and the controllers (controllers/) implement it; none of them
// sees an fmi2 type, and the FMI layer sees no physics.
#pragma once
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "model/variables.hpp"

namespace orbiflex {

// Header data of modelDescription.xml.
struct ComponentInfo {
  std::string name, description;
  double stopTime = 1.0;        // s, the default experiment
  double outputInterval = 1.0;  // s
  bool providesDirectionalDerivative = false;
};

// What a discrete-state update (an event) did.
struct EventUpdate {
  bool statesChanged = false;
  double nextEventTime = std::numeric_limits<double>::infinity();  // since the start, s
};

class Component {
 public:
  virtual ~Component() = default;

  virtual ComponentInfo info() const = 0;
  // Value reference = index into this table; continuous states have Binding::State.
  virtual const std::vector<Variable>& variables() const = 0;
  virtual int stateCount() const = 0;

  // `initialized` is false until initialization mode is left (and after a reset).
  virtual void setStartTime(double startTime) = 0;
  virtual double startTime() const = 0;
  virtual void setTime(double time) = 0;
  virtual void exitInitialization() = 0;
  virtual void reset() = 0;

  // Any variable's value (evaluating the equations when needed); setting a
  // state, input or parameter. Values are finite (the FMI layer checks).
  virtual double get(const Variable& v) = 0;
  virtual void set(const Variable& v, double value) = 0;
  virtual void getStates(double x[]) const = 0;
  virtual void setStates(const double x[]) = 0;
  virtual void getDerivatives(double dx[]) = 0;

  // solver.tolerance and solver.max_step, as set (model/variables.hpp).
  virtual SolverSettings solverSettings() const = 0;

  // At a time event: apply what happens there and name the next one. At any other time it
  // changes nothing and names the next event after now.
  virtual EventUpdate newDiscreteStates() { return {}; }

  // d unknown = sum_j (d unknown / d known_j) seed_j, unknowns being
  // derivatives or outputs and knowns states or inputs (FMI 2.0 §3.2.1).
  virtual void directionalDerivative(const std::vector<const Variable*>& unknowns,
                                     const std::vector<const Variable*>& knowns, const double seed[],
                                     double result[]) = 0;

  // Everything a snapshot (FMU state) must restore, as numbers.
  virtual std::vector<double> save() const = 0;
  virtual void restore(const std::vector<double>& state) = 0;
};

// The component an FMU's resources describe: resources/controller.json makes
// a controller (controllers/controller_factory.cpp), resources/oscillator.json
// the benchmark's reference oscillator (oscillator.hpp), otherwise the spacecraft
// of resources/spacecraft.json. Throws with a message naming the problem.
std::unique_ptr<Component> makeComponent(const std::string& resourceDirectory);

}  // namespace orbiflex
