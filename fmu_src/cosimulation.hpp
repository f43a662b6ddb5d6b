// The Co-Simulation step driver: integrates a Component (component.hpp)
// between communication points with SUNDIALS CVODE (linked statically), for
// the FMI 2 and FMI 3 Co-Simulation entry points alike. No FMI type here.
//
// - Inputs are held constant over a step (the component keeps the values the
//   master set). At a change of an input value the right-hand side jumps: with BDF the solver
//   goes on at its order and step, the rate in its history that after the jump
//   (nordsieck_jump.hpp: one right-hand side); otherwise (Adams, before CVODE's first step) it
//   restarts.
// - Time events (Component::newDiscreteStates' nextEventTime: the constant-rate
//   deployments' start and stop) are met exactly inside a step: the solver stops
//   at the event (CVODE's stop time), the component applies it, the solver
//   restarts from the new states. An event at the end of a step is applied
//   before doStep returns, so the states at a communication point are the
//   right limit.
// - Between steps CVODE keeps its history (order, step size) unless something
//   changed from outside: invalidate() (an FMU state restored, a parameter set,
//   a reset), an input changed where the history cannot be corrected, or an event. A restart reinitializes the CVODE instance
//   (no allocation) unless the method or the tolerances changed. The solver's own state is not part
//   of an FMU state: a restored snapshot restarts the solver. So that a
//   continuation from a snapshot is the same to the last bit as the one that
//   went on, the FMI layer calls invalidate() when it takes a snapshot too.
// - A failed step (CVODE error, or equations of motion that fail) throws
//   StepFailed with CVODE's message and puts the component back at the states,
//   time and event bookkeeping it had at the start of the step.
//
// Method, chosen by measurement (orbiflex-cosim-benchmark, tools/cosim_benchmark.cpp): BDF with
// Newton iteration on a dense Jacobian from forward differences (increments from the nominal
// values, cosimulation.cpp), a new Jacobian at most every 1000 steps (CVODE's default: 51; it
// also takes a new one whenever Newton's iteration fails to converge), kept over a restart.
// A sampled loop, insat2 + qclc every second, 0.05 orbit (4308 s, rtol 1e-8; the error: the plant
// driven by the loop's torques against the restart's run at rtol 1e-12, final pitch, roll, yaw):
//                                                       rhs      steps    error
//   the plant alone, free                               48.6 k   42.0 k
//   restart at each input change, Jacobian kept        109.6 k   74.4 k   5.2e-10 rad
//   history kept, z_1 = h f(t, y, u+) (nordsieck_jump)  73.2 k   56.0 k   1.9e-10 rad
//   ... z_1 += h (f(u+) - f(u-)) instead                77.9 k   56.6 k   2.0e-10 rad
//   ... and z_2..z_q += h^j/j! J^(j-1) Delta f          56.2 k   41.2 k   3.7e-7 rad
//   ... z_2 only                                        61.2 k   46.1 k   9.9e-9 rad
//   ... and the order cut to 2 (to 3)                   94.7 k   64.9 k   1.1e-9 rad (88.3 k, 2.4e-9)
//   restart, CVODE's Jacobian as it was                161 k
// A square wave of the three torques, 1-s steps for 300 s, changing sign at every step, restart /
// history kept (rhs; largest attitude error against the restart at rtol 1e-12): fel 23.2 k /
// 19.9 k, 2.3e-11 / 3.7e-11 rad; pmc 13.0 k / 10.7 k, 1.0e-11 / 1.6e-11; sfu 22.0 k / 22.4 k,
// 1.7e-8 / 2.1e-9; insat2 18.6 k / 19.5 k, 5.5e-10 / 6.6e-10; at 100 times the torque the restart
// takes fewer rhs (fel 26.1 k / 27.9 k, pmc 15.2 k / 17.7 k, sfu 36.5 k / 39.6 k, insat2 28.1 k /
// 33.1 k; errors 5.8e-10 / 5.7e-10, 7.9e-11 / 1.1e-10, 1.5e-8 / 2.8e-9, 3.8e-9 / 3.1e-9 rad).
// Internal steps and right-hand sides (rhs,
// difference quotients included) for one orbit in 10-s communication steps (insat2: one day in
// 60-s steps; the last column: 0.1 day; before the new increments, CVODE's difference quotients):
//                   Adams (functional)     BDF, exact Jacobian            BDF, difference quotients
//                                                                          every <= 51 steps  every <= 1000
//   pmc  rtol 1e-8   54.8 k steps  86 k rhs  57.7 k   62 k + 28.8 k dual dirs   58.5 k   92 k   58.5 k  64 k
//   pmc  rtol 1e-10  90.7 k       140 k     124 k    131 k + 62 k               124 k   192 k
//   fel  rtol 1e-8  160 k         284 k     109 k    115 k + 36 k               105 k   145 k   111 k  120 k
//   fel  rtol 1e-10 281 k         505 k     429 k    458 k + 143 k              427 k   599 k
//   sfu  rtol 1e-8   46.6 k        82 k      64.8 k   70 k + 11 k                63.4 k   79 k
//   insat2 rtol 1e-8 756 k       1410 k     759 k    796 k + 152 k              726 k   904 k
//   insat2 0.1 day                                                               70 k    87 k   69 k   73 k
// With the nominal increments a pmc orbit takes 58.4 k steps, 63.9 k rhs, 58 Jacobians, and ends
// within 3e-13 rad of the exact-Jacobian run. At the default tolerance (1e-8) BDF is never dearer
// than Adams in rhs once its Jacobians are rare (a pmc orbit converges with one Jacobian), and
// takes half Adams's rhs on the FEL and two thirds on INSAT II, presumably because their fast
// modes let functional iteration converge only in small steps; Adams wins at 1e-10. The exact Jacobian is the dearest: a
// dual-number direction costs about two rhs (pmc: 238 us against 115 us, orbiflex-check
// tangent-bench / bench), and with rare Jacobians its exactness buys nothing measurable.
// Method::Adams and Method::Bdf (the exact Jacobian, one Component::directionalDerivative per
// column, where the component provides them) stay selectable through setMethod.
//
// Cost per rhs of a pmc orbit (callgrind, instructions): 123 k in the equations of motion, 0.5 k
// in rhs() and the Plant around them, 17 k in CVODE itself (dense back-substitution 5.2 k, vector
// operations 5.5 k, Newton-matrix updates and LU), with CVODE compiled optimized (CMakeLists.txt;
// it was 61 k). Measured and left at CVODE's defaults (one orbit at rtol 1e-8; insat2 0.1 day):
// a Newton matrix updated every <= 100 steps instead of 20 (CVodeSetLSetupFrequency) takes 3.5 %
// fewer rhs on pmc, 5 % on fel, 4 % on sfu, 21 % on insat2, but doubles sfu's final attitude
// error against rtol 1e-11 (5.8e-9 -> 1.0e-8 rad); a Jacobian only when Newton's iteration fails
// (1-3 per orbit) saves 0-7 % of the rhs and makes fel's error 20 times larger (6e-10 ->
// 1.4e-8 rad); a nonlinear convergence coefficient of 0.2 instead of 0.1 saves 3.5 % on pmc.
//
// What sets the step: accuracy, not stability (Adams and BDF take the same steps). On pmc the
// local error estimate (weighted) is largest on the PV arrays' 0.1-Hz plate mode or its rate at
// the end of every one of the 540 communication steps of an orbit; their amplitude over an orbit
// is 4e-5 m, below the 1e-3 m nominal value, so the absolute tolerance rtol * nominal = 1e-11 m
// governs the step (0.01-0.1 s, order 5).
// With 100 times those absolute tolerances on the modal coordinates and rates the orbit takes
// 27.3 k steps and 30 k rhs, and the final attitude moves by 3e-9 rad; with 10^4 times it, by
// 1.4e-5 rad. The nominal values are the model's (model/variables.cpp), shared with Model Exchange.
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

  std::string solverName() const;  // e.g. "SUNDIALS CVODE 6.4.1, BDF, Newton iteration, difference-quotient Jacobian"
  // Right-hand sides, Jacobians and internal steps since start().
  struct Counters {
    long rhs = 0, jacobians = 0, steps = 0;
  };
  Counters counters() const;

 private:
  struct Solver;  // the SUNDIALS objects
  void restart(bool inputsOnly);  // inputsOnly: nothing but an input changed since the last step
  bool continueThroughInputJump();  // false: the solver must restart
  void integrateTo(double target);
  Component& component_;
  std::unique_ptr<Solver> solver_;
};

}  // namespace orbiflex
