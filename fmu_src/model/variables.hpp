// The one variable table (DESIGN §2): every FMI variable with its value
// reference, attributes and structural dependencies. modelDescription.xml is
// generated from it (tools/describe + model_description/), and the FMU binds
// value references through it, so the two cannot drift apart.
#pragma once
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "dynamics.hpp"
#include "model.hpp"

namespace orbiflex {

// Solver: a setting of the Co-Simulation solver (SolverSettings), a tunable parameter of every component.
enum class Binding { Time, State, Derivative, Input, Output, Parameter, Solver };

enum class OutputKind {
  TrueAnomaly, OrbitCount, AttitudeAngle, AngularVelocity, AngularAcceleration, AngularAccelerationMicroG, TipY, TipZ, PlateTip,
  TipElasticY, TipElasticZ, PlateTipElastic,
  CentreAcceleration, CentreOfMassShift, SystemInertia, EnergyKinetic, EnergyPotential, EnergyJacobi,
  SunCosine, SlewAngle, SlewTorque, SlewPower, Pointing, FltMass, FltForce, AngularMomentum, DeployLength,
  NodeDisplacement, Eclipse, Altitude, Density, SolarTorque, DragTorque
};

// Which field of the Spacecraft a parameter is.
enum class ParameterField {
  Period, Eccentricity, TrueAnomalyStart, AscendingNode, Inclination, PerigeeArgument,
  Mass, Inertia, CentreOfMass, Attach, Orientation, Length, Width, Frequency, EIy, EIz, D, Poisson, Damping,
  ThermalLength, SlewAngle, SlewDuration, SlewStart, DeployFrom, DeployTo, DeployStart, DeployDuration
};

struct Variable {
  std::string name, description, causality, variability, initial, unit;
  double start = std::numeric_limits<double>::quiet_NaN();
  double nominal = std::numeric_limits<double>::quiet_NaN();
  int derivativeOf = -1;          // value reference of the state this is the derivative of
  Binding binding = Binding::Time;
  int index = 0;                  // state/derivative/input index, or body index
  int i = 0, j = 0;               // component(s)
  OutputKind output = OutputKind::TrueAnomaly;
  ParameterField field = ParameterField::Mass;
  std::vector<int> dependencies;          // value references (Outputs / Derivatives)
  std::vector<int> initialDependencies;   // value references (InitialUnknowns)
};

// A variable with the FMI attributes its binding implies: time (independent),
// a state (an output, exact start) or its derivative (local), an input (start 0),
// an output, a tunable parameter (exact start); index as Variable::index.
Variable makeVariable(Binding binding, const std::string& name, const std::string& unit,
                      const std::string& description, int index = 0);

// The Co-Simulation solver's settings (../cosimulation.hpp), the parameters solver.tolerance (relative;
// used when fmi2SetupExperiment defines no tolerance; the DefaultExperiment's tolerance) and
// solver.max_step [s] (the largest internal step, 0 = unlimited) of every component's table. Model
// Exchange ignores them.
struct SolverSettings {
  double tolerance = 1e-8;
  double maxStep = 0;
  // The two variables (Binding::Solver, index 0 and 1) with these values as start values.
  std::vector<Variable> variables() const;
  double value(const Variable& v) const { return v.index == 0 ? tolerance : maxStep; }
  // Throws std::invalid_argument naming the variable unless 0 < tolerance < 1 and max_step >= 0.
  void set(const Variable& v, double value);
};

class VariableTable {
 public:
  explicit VariableTable(const Model& model);
  const std::vector<Variable>& all() const { return vars_; }
  int stateCount() const { return nq_ + n_; }
  int inputCount() const { return inputCount_; }

 private:
  int add(Variable v);
  void addStates(const Model& model);
  void addInputs(const Model& model);
  void addOutputs(const Model& model);
  void addParameters(const Model& model);
  void addDependencies(const Model& model);
  std::vector<Variable> vars_;
  int n_ = 0, nq_ = 0;  // speeds, configuration
  int firstState_ = 0, firstInput_ = 0, inputCount_ = 0;
};

// The spacecraft number a parameter stands for.
double& parameter(Spacecraft& sc, const Variable& v);
inline double parameter(const Spacecraft& sc, const Variable& v) { return parameter(const_cast<Spacecraft&>(sc), v); }
// An output's value from the last evaluation (data) and its outputQuantities() (and
// reducedDynamics() for M~ and F~); with dual numbers, its directional derivative too. Instantiated for double and DualNumber.
template <class S>
S outputValue(const Model& model, const DataT<S>& data, const Variable& v);

}  // namespace orbiflex
