// The Co-Simulation step driver: integrates a Component (component.hpp)
// between communication points with SUNDIALS CVODE (linked statically), for
// the FMI 2 and FMI 3 Co-Simulation entry points alike. No FMI type here.
//
// - Inputs are held constant over a step (the component keeps the values the
//   master set); a change of an input value restarts the solver, since the
//   right-hand side jumps there.
// - Time events (Component::newDiscreteStates' nextEventTime: the constant-rate
//   deployments' start and stop) are met exactly inside a step: the solver stops
//   at the event (CVODE's stop time), the component applies it, the solver
//   restarts from the new states. An event at the end of a step is applied
//   before doStep returns, so the states at a communication point are the
//   right limit.
// - Between steps CVODE keeps its history (order, step size) unless something
//   changed from outside: invalidate() (an FMU state restored, a parameter set,
//   a reset), an input changed, or an event. The solver's own state is not part
//   of an FMU state: a restored snapshot restarts the solver. So that a
//   continuation from a snapshot is the same to the last bit as the one that
//   went on, the FMI layer calls invalidate() when it takes a snapshot too.
// - A failed step (CVODE error, or equations of motion that fail) throws
//   StepFailed with CVODE's message and puts the component back at the states,
//   time and event bookkeeping it had at the start of the step.
//
// Method, chosen by measurement (tools/cosim_benchmark.cpp, README "How it is
// built"): Adams-Moulton with fixed-point (functional) iteration. The
// spacecraft's modes are undamped or lightly damped oscillations (eigenvalues
// on or near the imaginary axis), not stiff: BDF is not stable there above
// order 2 and so keeps to low order and small steps, while Adams runs at
// orders up to 12 and needs no Jacobian. One pmc orbit at rtol 1e-8 (pmc,
// 10-s communication steps): Adams 27 k steps / 53 k right-hand sides /
// 0.23 s; BDF with the exact Jacobian (n dual-number directions per
// Jacobian) about 3 times the steps and 4 times the wall time (numbers in the
// README). BDF (Method::Bdf, exact Jacobian from Component::directionalDerivative
// where the component provides it, CVODE's difference quotients otherwise)
// stays selectable for stiff configurations and for the benchmark.
//
// Absolute tolerances are the relative tolerance times each state's nominal
// value, as fmpy does for Model Exchange, so CS and ME runs at the same
// tolerance are comparable.
#pragma once
#include <memory>
#include <stdexcept>
#include <string>

#include "component.hpp"

namespace orbiflex {

struct StepFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class CoSimulation {
 public:
  enum class Method { Adams, Bdf, BdfDifferenceQuotients };

  explicit CoSimulation(Component& component);
  ~CoSimulation();
  CoSimulation(const CoSimulation&) = delete;
  CoSimulation& operator=(const CoSimulation&) = delete;

  // Relative tolerance (> 0) and largest internal step in s (0 = unlimited); restarts the solver.
  void configure(double relativeTolerance, double maxStep);
  void setMethod(Method method);
  // After initialization: processes the events at the start time and starts the solver from the
  // component's current states and time; zeroes the counters.
  void start();
  // Advances the component from its current time t by `step` (> 0, finite) to t + step. On failure
  // throws StepFailed with a message; the component is then back at its states and time of t.
  void doStep(double step);
  // The component's states were changed from outside (FMU state restored, reset, parameters set):
  // the solver restarts (and asks the component for its next time event) at the next doStep.
  void invalidate();
  // The component's current time (its independent variable), s.
  double time() const;

  std::string solverName() const;  // e.g. "SUNDIALS CVODE 6.4.1, Adams-Moulton, functional iteration"
  // Right-hand sides, Jacobians and internal steps since start().
  struct Counters {
    long rhs = 0, jacobians = 0, steps = 0;
  };
  Counters counters() const;

 private:
  struct Solver;  // the SUNDIALS objects
  void restart();
  void integrateTo(double target);
  Component& component_;
  std::unique_ptr<Solver> solver_;
};

}  // namespace orbiflex
