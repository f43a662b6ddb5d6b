#include "cosimulation.hpp"

#include "nordsieck_jump.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_config.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace orbiflex {

namespace {
// Two times closer than this (relative) are the same instant: the step end, an event.
double sameInstant(double t) { return 1e-12 * std::max(1.0, std::abs(t)); }
// Internal steps between two Jacobians at most (CVODE's default: 51). The Jacobian only serves
// Newton's iteration, and CVODE evaluates a new one whenever the iteration fails to converge or
// the step changed much; a pmc orbit converges with a single one (cosimulation.hpp).
constexpr long kStepsPerJacobian = 1000;
}  // namespace

struct CoSimulation::Solver {
  explicit Solver(Component& c) : component(c) {
    const auto& vars = c.variables();
    for (const Variable& v : vars) {
      if (v.binding == Binding::Time) timeVariable = &v;
      if (v.binding == Binding::Input) inputs.push_back(&v);
    }
    n = c.stateCount();
    states.resize(n);
    derivatives.resize(n);
    nominals.assign(n, 1.0);
    for (const Variable& v : vars) {
      if (v.binding == Binding::State && std::isfinite(v.nominal)) nominals[v.index] = v.nominal;
      if (v.binding == Binding::State) states[v.index] = &v;
      if (v.binding == Binding::Derivative) derivatives[v.index] = &v;
    }
    heldInputs.assign(inputs.size(), std::numeric_limits<double>::quiet_NaN());
    seed.assign(n, 0.0);
    if (SUNContext_Create(nullptr, &context) != 0) throw std::runtime_error("SUNDIALS context creation failed");
    if (n > 0) {
      y = N_VNew_Serial(n, context);
      absoluteTolerance = N_VNew_Serial(n, context);
      rate = N_VNew_Serial(n, context);
      jacobianKept.resize(static_cast<std::size_t>(n) * n);
    }
  }
  ~Solver() {
    free();
    if (y) N_VDestroy(y);
    if (absoluteTolerance) N_VDestroy(absoluteTolerance);
    if (rate) N_VDestroy(rate);
    SUNContext_Free(&context);
  }
  void free() {
    if (memory) CVodeFree(&memory);
    if (linearSolver) SUNLinSolFree(linearSolver);
    if (matrix) SUNMatDestroy(matrix);
    if (nonlinearSolver) SUNNonlinSolFree(nonlinearSolver);
    memory = nullptr;
    linearSolver = nullptr;
    matrix = nullptr;
    nonlinearSolver = nullptr;
  }

  // dx/dt of the component at (t, x): CVODE's right-hand side. A failure of the equations of
  // motion is recoverable (CVODE retries with a smaller step); its message is kept for the report.
  static int rhs(double t, N_Vector y, N_Vector dy, void* self) {
    auto& s = *static_cast<Solver*>(self);
    ++s.counters.rhs;
    try {
      s.component.setTime(t);
      s.component.setStates(N_VGetArrayPointer(y));
      s.component.getDerivatives(N_VGetArrayPointer(dy));
      for (int i = 0; i < s.n; ++i)
        if (!std::isfinite(NV_Ith_S(dy, i))) throw std::runtime_error("the state derivatives are not finite at t = " + std::to_string(t) + " s");
      return 0;
    } catch (const std::exception& e) {
      s.componentError = e.what();
      return 1;
    }
  }

  // The exact Jacobian d(dx/dt)/dx, one column (a directional derivative in the direction of one
  // state) at a time: n evaluations of the equations of motion on dual numbers.
  static int jacobian(double t, N_Vector y, N_Vector, SUNMatrix J, void* self, N_Vector, N_Vector, N_Vector) {
    auto& s = *static_cast<Solver*>(self);
    try {
      s.component.setTime(t);
      s.component.setStates(N_VGetArrayPointer(y));
      for (int j = 0; j < s.n; ++j) {
        s.seed[j] = 1.0;
        s.component.directionalDerivative(s.derivatives, s.states, s.seed.data(), SUNDenseMatrix_Column(J, j));
        s.seed[j] = 0.0;
      }
      return 0;
    } catch (const std::exception& e) {
      s.componentError = e.what();
      return 1;
    }
  }

  // The Jacobian d(dx/dt)/dx by forward differences, column j from the increment sqrt(eps)
  // max(|x_j|, nominal_j). (CVODE's own, cvLsDenseDQJac, takes max(sqrt(eps) |x_j|, c h |f| / w_j),
  // w the error weights: at the first step, h ~ 1e-5 s, that is ~1e-27 on a modal coordinate at
  // zero, below the round-off of the right-hand side; with that Jacobian kept for many steps
  // Newton's iteration stops too early and accepts inaccurate steps: a free INSAT II in 1-s
  // communication steps took 4.7 k steps instead of 43 k, 6e-7 rad off.) The Jacobian is kept for
  // the restart after an input change: there the Jacobian of the states is the one of just before
  // the jump in the inputs to the accuracy Newton's iteration needs, and CVODE asks again, and
  // gets a new one, if the iteration does not converge with it.
  static int differenceQuotients(double t, N_Vector y, N_Vector fy, SUNMatrix J, void* self, N_Vector column,
                                 N_Vector, N_Vector) {
    auto& s = *static_cast<Solver*>(self);
    if (s.reuseJacobian) {
      s.reuseJacobian = false;
      std::copy(s.jacobianKept.begin(), s.jacobianKept.end(), SUNDenseMatrix_Data(J));
      return 0;
    }
    const double root = std::sqrt(std::numeric_limits<double>::epsilon());
    for (int j = 0; j < s.n; ++j) {
      const double saved = NV_Ith_S(y, j);
      const double increment = root * std::max(std::abs(saved), s.nominals[j]);
      NV_Ith_S(y, j) = saved + increment;
      const int flag = rhs(t, y, column, self);
      NV_Ith_S(y, j) = saved;
      if (flag != 0) return flag;
      double* out = SUNDenseMatrix_Column(J, j);
      for (int i = 0; i < s.n; ++i) out[i] = (NV_Ith_S(column, i) - NV_Ith_S(fy, i)) / increment;
    }
    std::copy(SUNDenseMatrix_Data(J), SUNDenseMatrix_Data(J) + s.n * s.n, s.jacobianKept.begin());
    s.jacobianValid = true;
    return 0;
  }

  static void errorHandler(int, const char*, const char* function, char* message, void* self) {
    static_cast<Solver*>(self)->solverError = std::string(function) + ": " + message;
  }

  void check(int flag, const char* what) const {
    if (flag < 0) throw std::runtime_error(std::string("SUNDIALS ") + what + " failed (" + CVodeGetReturnFlagName(flag) + ")");
  }

  // Starts CVODE at (t, y): a new instance after a change of method or tolerances, else the
  // current one reinitialized (its memory kept: a sampled loop restarts it at every sample).
  // After an input change (inputsOnly) the kept Jacobian serves again; any other restart starts
  // afresh (so a restored FMU state continues as the original did). CVODE estimates the first step
  // either way: starting with the last step taken, at order 1, fails Newton's iteration and the
  // error test more often than not (insat2 + qclc sampled every second: 144 k rhs instead of 110 k).
  void start(double t, bool inputsOnly) {
    if (!memory || settingsChanged) {
      create(t);
      settingsChanged = false;
      jacobianValid = reuseJacobian = false;
      return;
    }
    check(CVodeReInit(memory, t, y), "CVodeReInit");
    if (!inputsOnly) jacobianValid = false;
    reuseJacobian = jacobianValid;
  }

  // Creates CVODE at (t, y) with the configured method and tolerances.
  void create(double t) {
    free();
    memory = CVodeCreate(method == Method::Adams ? CV_ADAMS : CV_BDF, context);
    if (!memory) throw std::runtime_error("CVodeCreate failed");
    check(CVodeInit(memory, rhs, t, y), "CVodeInit");
    check(CVodeSetUserData(memory, this), "CVodeSetUserData");
    check(CVodeSetErrHandlerFn(memory, errorHandler, this), "CVodeSetErrHandlerFn");
    for (int i = 0; i < n; ++i) NV_Ith_S(absoluteTolerance, i) = relativeTolerance * nominals[i];
    check(CVodeSVtolerances(memory, relativeTolerance, absoluteTolerance), "CVodeSVtolerances");
    check(CVodeSetMaxStep(memory, maxStep), "CVodeSetMaxStep");
    check(CVodeSetMaxNumSteps(memory, -1), "CVodeSetMaxNumSteps");  // a communication step may be an orbit
    if (method == Method::Adams) {
      nonlinearSolver = SUNNonlinSol_FixedPoint(y, 0, context);
      check(CVodeSetNonlinearSolver(memory, nonlinearSolver), "CVodeSetNonlinearSolver");
    } else {
      matrix = SUNDenseMatrix(n, n, context);
      linearSolver = SUNLinSol_Dense(y, matrix, context);
      check(CVodeSetLinearSolver(memory, linearSolver, matrix), "CVodeSetLinearSolver");
      check(CVodeSetJacEvalFrequency(memory, kStepsPerJacobian), "CVodeSetJacEvalFrequency");
      if (method == Method::Bdf && component.info().providesDirectionalDerivative)
        check(CVodeSetJacFn(memory, jacobian), "CVodeSetJacFn");
      if (method == Method::BdfDifferenceQuotients) check(CVodeSetJacFn(memory, differenceQuotients), "CVodeSetJacFn");
    }
  }

  // Internal steps and Jacobians of the current CVODE run.
  Counters run() const {
    Counters c;
    if (memory) CVodeGetNumSteps(memory, &c.steps);
    if (linearSolver) CVodeGetNumJacEvals(memory, &c.jacobians);
    return c;
  }

  Component& component;
  const Variable* timeVariable = nullptr;
  std::vector<const Variable*> inputs, states, derivatives;
  std::vector<double> nominals, heldInputs, seed;
  int n = 0;
  Method method = Method::BdfDifferenceQuotients;
  double relativeTolerance = 1e-8, maxStep = 0;
  double nextEvent = std::numeric_limits<double>::infinity();  // absolute time
  bool restartNeeded = true;
  bool settingsChanged = true;  // method or tolerances changed since CVODE was created
  Counters counters;  // right-hand sides since start(); steps and Jacobians of the CVODE runs before the current one
  std::string componentError, solverError;

  SUNContext context = nullptr;
  N_Vector y = nullptr, absoluteTolerance = nullptr;
  N_Vector rate = nullptr;  // f(t, y, u+) at an input jump
  std::vector<double> jacobianKept;  // column-major, the last difference-quotient Jacobian
  bool jacobianValid = false, reuseJacobian = false;
  void* memory = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linearSolver = nullptr;
  SUNNonlinearSolver nonlinearSolver = nullptr;
};

CoSimulation::CoSimulation(Component& component) : component_(component), solver_(std::make_unique<Solver>(component)) {}

CoSimulation::~CoSimulation() = default;

void CoSimulation::configure(double relativeTolerance, double maxStep) {
  if (!(relativeTolerance > 0 && relativeTolerance < 1))
    throw std::invalid_argument("the relative tolerance must be > 0 and < 1 (got " + std::to_string(relativeTolerance) + ")");
  if (!(maxStep >= 0 && std::isfinite(maxStep)))
    throw std::invalid_argument("the largest internal step must be >= 0 and finite (got " + std::to_string(maxStep) + ")");
  solver_->relativeTolerance = relativeTolerance;
  solver_->maxStep = maxStep;
  solver_->settingsChanged = true;
  invalidate();
}

void CoSimulation::setMethod(Method method) {
  solver_->method = method;
  solver_->settingsChanged = true;
  invalidate();
}

void CoSimulation::start() {
  solver_->counters = Counters{};
  solver_->free();
  restart(false);
}

void CoSimulation::invalidate() { solver_->restartNeeded = true; }

double CoSimulation::time() const { return component_.get(*solver_->timeVariable); }

// Applies the events due now, learns the next one and (re)starts CVODE at the current states.
void CoSimulation::restart(bool inputsOnly) {
  Solver& s = *solver_;
  const EventUpdate update = component_.newDiscreteStates();
  s.nextEvent = std::isfinite(update.nextEventTime) ? component_.startTime() + update.nextEventTime
                                                     : std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.inputs.size(); ++i) s.heldInputs[i] = component_.get(*s.inputs[i]);
  s.restartNeeded = false;
  if (s.n == 0) return;
  const Counters run = s.run();
  s.counters.steps += run.steps;
  s.counters.jacobians += run.jacobians;
  component_.getStates(N_VGetArrayPointer(s.y));
  s.start(time(), inputsOnly);
}

// At an input change and nothing else: CVODE's history given the rate after the jump, f(t, y, u+)
// (nordsieck_jump.hpp), so that it goes on at its order and step.
bool CoSimulation::continueThroughInputJump() {
  Solver& s = *solver_;
  if (s.n == 0 || !s.memory) return false;
  const double t = time();
  if (Solver::rhs(t, s.y, s.rate, &s) != 0 || !continueWithRate(s.memory, t, s.rate)) return false;
  for (std::size_t i = 0; i < s.inputs.size(); ++i) s.heldInputs[i] = component_.get(*s.inputs[i]);
  return true;
}

// One CVODE run from the current time to `target` (<= the next event), stopping exactly there.
void CoSimulation::integrateTo(double target) {
  Solver& s = *solver_;
  if (s.n > 0) {
    s.componentError.clear();
    s.solverError.clear();
    s.check(CVodeSetStopTime(s.memory, target), "CVodeSetStopTime");
    double reached = time();
    const int flag = CVode(s.memory, target, s.y, &reached, CV_NORMAL);
    if (flag < 0) {
      std::string message = "CVODE failed at t = " + std::to_string(reached) + " s (" + CVodeGetReturnFlagName(flag) + ")";
      if (!s.solverError.empty()) message += ": " + s.solverError;
      if (!s.componentError.empty()) message += "; the model reported: " + s.componentError;
      throw StepFailed(message);
    }
    component_.setStates(N_VGetArrayPointer(s.y));
  }
  component_.setTime(target);
}

void CoSimulation::doStep(double step) {
  if (!(step > 0 && std::isfinite(step)))
    throw std::invalid_argument("the communication step must be > 0 and finite (got " + std::to_string(step) + ")");
  Solver& s = *solver_;
  const std::vector<double> saved = component_.save();  // the last good state, for a failure
  try {
    bool inputChanged = false;
    for (std::size_t i = 0; i < s.inputs.size() && !inputChanged; ++i)
      inputChanged = component_.get(*s.inputs[i]) != s.heldInputs[i];
    if (s.restartNeeded || (inputChanged && !continueThroughInputJump())) restart(!s.restartNeeded);
    const double end = time() + step;
    for (double t = time(); end - t > sameInstant(end); t = time()) {
      const bool eventFirst = s.nextEvent < end - sameInstant(end);
      integrateTo(eventFirst ? s.nextEvent : end);
      if (eventFirst || std::abs(s.nextEvent - end) <= sameInstant(end)) restart(false);  // apply the event
    }
    component_.setTime(end);
  } catch (const std::exception& e) {
    component_.restore(saved);
    invalidate();
    if (dynamic_cast<const StepFailed*>(&e)) throw;
    throw StepFailed(e.what());
  }
}

std::string CoSimulation::solverName() const {
  std::string name = std::string("SUNDIALS CVODE ") + SUNDIALS_VERSION;
  switch (solver_->method) {
    case Method::Adams: return name + ", Adams-Moulton, functional iteration";
    case Method::Bdf:
      return name + ", BDF, Newton iteration, " +
             (component_.info().providesDirectionalDerivative ? "exact Jacobian" : "difference-quotient Jacobian");
    case Method::BdfDifferenceQuotients: return name + ", BDF, Newton iteration, difference-quotient Jacobian";
  }
  return name;
}

CoSimulation::Counters CoSimulation::counters() const {
  Counters c = solver_->counters;
  const Counters run = solver_->run();
  c.steps += run.steps;
  c.jacobians += run.jacobians;
  return c;
}

}  // namespace orbiflex
