#include "variables.hpp"

#include "constants.hpp"

#include <algorithm>
#include <cmath>

#include "rotation.hpp"
#include <stdexcept>

namespace orbiflex {

namespace {
const char* kAxis[3] = {"x", "y", "z"};
const char* kAttitude[3] = {"pitch", "roll", "yaw"};
constexpr double kNominalAngle = 0.1;      // rad
constexpr double kNominalRate = 1e-3;      // rad/s, about an orbital rate
constexpr double kNominalModal = 1e-3;     // m: modal coordinates are millimetres
const int kInertiaPairs[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
const char* kInertiaNames[6] = {"xx", "yy", "zz", "xy", "xz", "yz"};

constexpr double kMicroG = 9.80665e-6;  // m/s^2

// The local row a tip output reads (Y: 1, Z: 2) and whether it is Eq. (4.1)'s
// elastic part alone rather than the total, elastic plus thermal deflection.
int tipRow(OutputKind kind) { return kind == OutputKind::TipY || kind == OutputKind::TipElasticY ? 1 : 2; }
bool elasticTip(OutputKind kind) {
  return kind == OutputKind::TipElasticY || kind == OutputKind::TipElasticZ || kind == OutputKind::PlateTipElastic;
}

// Value references of the attitude angles and of the modal coordinates of
// body k and its ancestors: what a body's orientation and position depend on.
std::vector<int> chainStates(const Model& model, int firstState, int k) {
  std::vector<int> deps;
  for (int i = 0; i < model.attitudeCount(); ++i) deps.push_back(firstState + i);
  for (int b = k; b >= 0; b = model.joint(b).parent)
    for (int r = 0; r < model.body(b).modeCount(); ++r) deps.push_back(firstState + model.configurationOffset(b) + r);
  return deps;
}

Variable output(const std::string& name, const std::string& unit, const std::string& description, OutputKind kind,
                int body = 0, int i = 0, int j = 0) {
  Variable v = makeVariable(Binding::Output, name, unit, description, body);
  v.output = kind;
  v.i = i;
  v.j = j;
  return v;
}

Variable param(const std::string& name, const std::string& unit, const std::string& description, ParameterField f,
               int body = -1, int i = 0, int j = 0) {
  Variable v = makeVariable(Binding::Parameter, name, unit, description, body);
  v.field = f;
  v.i = i;
  v.j = j;
  return v;
}
}  // namespace

Variable makeVariable(Binding binding, const std::string& name, const std::string& unit,
                      const std::string& description, int index) {
  Variable v;
  v.name = name;
  v.unit = unit;
  v.description = description;
  v.binding = binding;
  v.index = index;
  v.variability = "continuous";
  switch (binding) {
    case Binding::Time: v.causality = "independent"; break;
    case Binding::State: v.causality = "output"; v.initial = "exact"; break;  // every state an output too
    case Binding::Derivative: v.causality = "local"; break;
    case Binding::Input: v.causality = "input"; v.start = 0.0; break;
    case Binding::Output: v.causality = "output"; break;
    case Binding::Parameter:
    case Binding::Solver: v.causality = "parameter"; v.variability = "tunable"; v.initial = "exact"; break;
  }
  return v;
}

std::vector<Variable> SolverSettings::variables() const {
  std::vector<Variable> vars{
      makeVariable(Binding::Solver, "solver.tolerance", "",
                   "Relative tolerance of the Co-Simulation solver when the experiment defines none", 0),
      makeVariable(Binding::Solver, "solver.max_step", "s", "Largest internal step of the Co-Simulation solver (0: unlimited)", 1)};
  for (Variable& v : vars) v.start = value(v);
  return vars;
}

void SolverSettings::set(const Variable& v, double value) {
  if (v.index == 0 && !(value > 0 && value < 1))
    throw std::invalid_argument(v.name + " must be > 0 and < 1 (got " + std::to_string(value) + ")");
  if (v.index == 1 && !(value >= 0))
    throw std::invalid_argument(v.name + " must be >= 0 (got " + std::to_string(value) + ")");
  (v.index == 0 ? tolerance : maxStep) = value;
}

VariableTable::VariableTable(const Model& model)
    : n_(model.coordinateCount()), nq_(model.configurationCount()) {
  add(makeVariable(Binding::Time, "time", "s", "Simulation time"));
  addStates(model);
  addInputs(model);
  addOutputs(model);
  addParameters(model);
  addDependencies(model);
}

int VariableTable::add(Variable v) {
  vars_.push_back(std::move(v));
  return static_cast<int>(vars_.size()) - 1;
}

void VariableTable::addStates(const Model& model) {
  // Configuration (names, units, nominal values), then the speeds.
  std::vector<std::string> names, units, descriptions, rateNames, rateUnits, rateDescriptions;
  std::vector<double> nominal, rateNominal;
  if (model.quaternion()) {
    const char* parts[4] = {"w", "x", "y", "z"};
    for (int i = 0; i < 4; ++i) {
      names.push_back(std::string("quaternion.") + parts[i]);
      units.push_back("");
      descriptions.push_back(std::string("Attitude quaternion of F_c relative to F_s, ") + (i ? "vector part " : "scalar part ") +
                             parts[i]);
      nominal.push_back(1.0);
    }
    for (int i = 0; i < 3; ++i) {
      rateNames.push_back(std::string("omega.") + kAxis[i]);
      rateUnits.push_back("rad/s");
      rateDescriptions.push_back(std::string("Angular velocity of F_c relative to F_s about its ") + kAxis[i] + " axis");
      rateNominal.push_back(kNominalRate);
    }
  } else {
    const char* about[3] = {"Pitch about the orbit normal X_s (Fig. 2-4)", "Roll about Z_1", "Yaw about Y_2"};
    for (int i = 0; i < 3; ++i) {
      names.push_back(kAttitude[i]);
      units.push_back("rad");
      descriptions.push_back(about[i]);
      nominal.push_back(kNominalAngle);
      rateNames.push_back(std::string(kAttitude[i]) + "_rate");
      rateUnits.push_back("rad/s");
      rateDescriptions.push_back(std::string("Rate of ") + kAttitude[i]);
      rateNominal.push_back(kNominalRate);
    }
  }
  for (int k = 0; k < model.bodyCount(); ++k) {
    const BodySpec& b = model.spacecraft().bodies[k];
    const BodyModel& bm = model.body(k);
    const auto coords = b.coordinateNames();
    for (std::size_t r = 0; r < coords.size(); ++r) {
      const std::string name = b.name + "." + coords[r];
      names.push_back(name);
      units.push_back("m");
      descriptions.push_back("Modal coordinate of " + b.name + (b.kind == BodyKind::Modal ? " (the mode's largest nodal translation)"
                                                                                       : " (unit tip displacement)"));
      nominal.push_back(kNominalModal);
      rateNames.push_back(name + "_rate");
      rateUnits.push_back("m/s");
      rateDescriptions.push_back("Rate of " + name);
      rateNominal.push_back(kNominalModal * bm.modalFrequency(r));
    }
  }
  names.insert(names.end(), rateNames.begin(), rateNames.end());
  units.insert(units.end(), rateUnits.begin(), rateUnits.end());
  descriptions.insert(descriptions.end(), rateDescriptions.begin(), rateDescriptions.end());
  nominal.insert(nominal.end(), rateNominal.begin(), rateNominal.end());
  const Eigen::VectorXd x0 = model.initialState();
  firstState_ = static_cast<int>(vars_.size());
  for (int i = 0; i < nq_ + n_; ++i) {
    Variable v = makeVariable(Binding::State, names[i], units[i], descriptions[i], i);
    v.start = x0(i);
    v.nominal = nominal[i];
    add(v);
  }
  for (int i = 0; i < nq_ + n_; ++i) {
    const std::string& unit = vars_[firstState_ + i].unit;
    Variable v = makeVariable(Binding::Derivative, "der(" + vars_[firstState_ + i].name + ")",
                              unit.empty() ? "1/s" : unit + "/s", "", i);
    v.derivativeOf = firstState_ + i;
    add(v);
  }
}

void VariableTable::addInputs(const Model& model) {
  firstInput_ = static_cast<int>(vars_.size());
  const char* names[6] = {"Q_pitch", "Q_roll", "Q_yaw", "torque_x", "torque_y", "torque_z"};
  // With a quaternion the generalized torques on the speeds omega are the body-frame torques themselves.
  for (int i = model.quaternion() ? 3 : 0; i < 6; ++i) {
    add(makeVariable(Binding::Input, names[i], "N.m",
                     i < 3 ? std::string("Generalized control torque on ") + kAttitude[i]
                           : std::string("Body-frame torque on the central body about its ") + kAxis[i - 3] + " axis",
                     i));
  }
  inputCount_ = static_cast<int>(vars_.size()) - firstInput_;
}

void VariableTable::addOutputs(const Model& model) {
  add(output("true_anomaly", "rad", "True anomaly theta of the orbit", OutputKind::TrueAnomaly));
  add(output("orbit_count", "", "Orbits flown, (theta - theta_0) / 2 pi", OutputKind::OrbitCount));
  if (model.quaternion())
    for (int i = 0; i < 3; ++i)
      add(output(kAttitude[i], "rad", std::string(i == 0 ? "Pitch about X_s" : i == 1 ? "Roll about Z_1" : "Yaw about Y_2") +
                 " from the quaternion (Fig. 2-4's sequence; roll in [-90, 90] deg)", OutputKind::AttitudeAngle, 0, i));
  for (int i = 0; i < 3; ++i)
    add(output(std::string("angular_velocity.") + kAxis[i], "rad/s",
               "Librational angular velocity in F_c without the orbital rate (Eq. 3.11)", OutputKind::AngularVelocity, 0, i));
  for (int i = 0; i < 3; ++i)
    add(output(std::string("angular_acceleration.") + kAxis[i], "rad/s2",
               "Rate of the librational angular velocity of Eq. 3.11 in F_c", OutputKind::AngularAcceleration, 0, i));
  for (int i = 0; i < 3; ++i)
    add(output(std::string("angular_acceleration_ug.") + kAxis[i], "ug/m",
               "Angular acceleration in micro-g per metre from O_c (§4.3.3)", OutputKind::AngularAccelerationMicroG, 0, i));
  const BodySpec& central = model.spacecraft().bodies[0];
  if (central.flexible())
    for (int i = central.kind == BodyKind::Beam ? 1 : 2; i < 3; ++i)
      add(output(central.name + ".centre_acceleration." + kAxis[i], "ug",
                 "Elastic acceleration at the centre of the central body (Eq. 4.3)", OutputKind::CentreAcceleration, 0, i));
  for (int k = 0; k < model.bodyCount(); ++k) {
    const BodySpec& b = model.spacecraft().bodies[k];
    for (int i = 0; i < 3; ++i)
      add(output(b.name + ".sun." + kAxis[i], "", "Cosine of the solar incidence angle on the body's axis (Eq. 2.8)",
                 OutputKind::SunCosine, k, i));
    if (b.deploy.active)
      add(output(b.name + ".deployed_length", "m", "Deployed length (§4.5)", OutputKind::DeployLength, k));
    if (b.slew.active) {
      add(output(b.name + ".slew_angle", "rad", "Prescribed slew angle (Eq. 4.4)", OutputKind::SlewAngle, k));
      add(output(b.name + ".slew_torque", "N.m", "Torque about the slew axis that enforces the slew", OutputKind::SlewTorque, k));
      add(output(b.name + ".slew_power", "W", "Power the slew drive delivers (torque times slew rate)", OutputKind::SlewPower, k));
    }
    if (b.kind == BodyKind::Beam) {
      add(output(b.name + ".tip_y", "m",
                 "Total tip deflection along the beam's Y, elastic (Eq. 4.1) plus thermal (Eq. 2.17)", OutputKind::TipY, k));
      add(output(b.name + ".tip_z", "m",
                 "Total tip deflection along the beam's Z, elastic (Eq. 4.1) plus thermal (Eq. 2.17)", OutputKind::TipZ, k));
      add(output(b.name + ".tip_elastic_y", "m", "Elastic tip deflection along the beam's Y (Eq. 4.1)",
                 OutputKind::TipElasticY, k));
      add(output(b.name + ".tip_elastic_z", "m", "Elastic tip deflection along the beam's Z (Eq. 4.1)",
                 OutputKind::TipElasticZ, k));
    } else if (b.kind == BodyKind::Plate) {
      add(output(b.name + ".tip", "m",
                 "Total tip deflection of the plate's centre line y = 0, elastic (Eq. 4.2a) plus thermal (Eq. 2.18)",
                 OutputKind::PlateTip, k));
      add(output(b.name + ".tip_elastic", "m", "Elastic tip deflection of the plate's centre line y = 0 (Eq. 4.2a)",
                 OutputKind::PlateTipElastic, k));
    }
    for (int node : b.modal.outputNodes)
      for (int i = 0; i < 3; ++i)
        add(output(b.name + ".node" + std::to_string(node) + "." + kAxis[i], "m",
                   "Elastic displacement of FE node " + std::to_string(node) + " in the body's frame",
                   OutputKind::NodeDisplacement, k, i, node));
  }
  for (int i = 0; i < 3; ++i)
    add(output(std::string("cm_shift.") + kAxis[i], "m", "Shift of the centre of mass C^f from C^i in F_c (Eq. 2.12b)",
               OutputKind::CentreOfMassShift, 0, i));
  for (int p = 0; p < 6; ++p)
    add(output(std::string("system_inertia.") + kInertiaNames[p], "kg.m2",
               "System inertia tensor about the instantaneous centre of mass in F_c (Eq. 2.36)", OutputKind::SystemInertia, 0,
               kInertiaPairs[p][0], kInertiaPairs[p][1]));
  if (model.spacecraft().pointing.tip >= 0) {
    const char* names[4] = {"pointing.x", "pointing.y", "pointing.z", "pointing.total"};
    for (int i = 0; i < 4; ++i)
      add(output(names[i], "m", "Manipulator pointing error in F_s, target minus tip (Eq. 4.5)", OutputKind::Pointing, 0, i));
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      add(output("flt.M_" + std::to_string(i + 1) + std::to_string(j + 1), "kg.m2",
                 "Reduced librational mass matrix M~ of Eq. 5.8a", OutputKind::FltMass, 0, i, j));
  for (int i = 0; i < 3; ++i)
    add(output("flt.F_" + std::to_string(i + 1), "N.m", "Reduced librational force F~ of Eq. 5.8a (no control torque)",
               OutputKind::FltForce, 0, i));
  for (int i = 0; i < 3; ++i)
    add(output(std::string("angular_momentum.") + kAxis[i], "kg.m2/s",
               "Angular momentum about the centre of mass relative to the orbit, in F_s", OutputKind::AngularMomentum, 0, i));
  const EnvironmentSpec& env = model.spacecraft().environment;
  if (model.environmentActive()) {
    add(output("environment.eclipse", "", "1 in the Earth's cylindrical shadow, else 0", OutputKind::Eclipse));
    add(output("environment.altitude", "m", "Altitude above the Earth's equatorial radius (Kepler orbit)",
               OutputKind::Altitude));
  }
  if (env.drag) add(output("environment.density", "kg/m3", "Atmospheric density", OutputKind::Density));
  for (int i = 0; i < 3; ++i) {
    if (env.solarPressure)
      add(output(std::string("srp_torque.") + kAxis[i], "N.m", "Solar radiation pressure torque about C^f in F_c",
                 OutputKind::SolarTorque, 0, i));
    if (env.drag)
      add(output(std::string("drag_torque.") + kAxis[i], "N.m", "Aerodynamic drag torque about C^f in F_c",
                 OutputKind::DragTorque, 0, i));
  }
  add(output("energy.kinetic", "J", "Kinetic energy relative to the orbiting centre of mass", OutputKind::EnergyKinetic));
  add(output("energy.potential", "J", "Gravity-gradient (Eq. 2.38, less -mu M/R) plus strain energy", OutputKind::EnergyPotential));
  add(output("energy.jacobi", "J", "Jacobi integral T2 - T0 + U (conserved in a circular orbit)", OutputKind::EnergyJacobi));
}

void VariableTable::addParameters(const Model& model) {
  add(param("orbit.period", "s", "Keplerian period", ParameterField::Period));
  add(param("orbit.eccentricity", "", "Eccentricity", ParameterField::Eccentricity));
  add(param("orbit.true_anomaly_start", "rad", "True anomaly at the start time", ParameterField::TrueAnomalyStart));
  add(param("orbit.ascending_node", "rad", "Longitude of the ascending node rho (Eq. 2.3): the sun lies at rho from the node",
            ParameterField::AscendingNode));
  add(param("orbit.inclination", "rad", "Inclination i to the ecliptic (Eq. 2.3)", ParameterField::Inclination));
  add(param("orbit.perigee_argument", "rad", "Argument of the perigee omega (Eq. 2.3)", ParameterField::PerigeeArgument));
  for (int k = 0; k < model.bodyCount(); ++k) {
    const BodySpec& b = model.spacecraft().bodies[k];
    const std::string& n = b.name;
    if (b.kind != BodyKind::Modal)  // a modal body's mass is its nodes'
      add(param(n + ".mass", "kg", "Mass of " + n, ParameterField::Mass, k));
    if (b.kind == BodyKind::Rigid) {
      for (int p = 0; p < 6; ++p)
        add(param(n + ".inertia." + kInertiaNames[p], "kg.m2", "Inertia tensor entry about the body's cm", ParameterField::Inertia,
                  k, kInertiaPairs[p][0], kInertiaPairs[p][1]));
      for (int i = 0; i < 3; ++i)
        add(param(n + ".cm." + kAxis[i], "m", "Centre of mass in the body frame", ParameterField::CentreOfMass, k, i));
    }
    if (k > 0) {
      for (int i = 0; i < 3; ++i)
        add(param(n + ".attach." + kAxis[i], "m", "Attachment point in the parent's frame", ParameterField::Attach, k, i));
      for (int i = 0; i < 3; ++i)
        add(param(n + ".orientation." + kAxis[i], "rad", "Rigid orientation about the parent's axes (Eq. 2.30a)",
                  ParameterField::Orientation, k, i));
    }
    if (b.flexible()) {
      add(param(n + ".length", "m", "Length", ParameterField::Length, k));
      if (b.kind == BodyKind::Plate) add(param(n + ".width", "m", "Width", ParameterField::Width, k));
      if (b.stiffnessFromFrequency) {
        add(param(n + ".frequency", "Hz", "First bending frequency (sets the stiffness)", ParameterField::Frequency, k));
      } else if (b.kind == BodyKind::Beam) {
        add(param(n + ".EI_y", "N.m2", "Bending stiffness about Y (bending along Z)", ParameterField::EIy, k));
        add(param(n + ".EI_z", "N.m2", "Bending stiffness about Z (bending along Y)", ParameterField::EIz, k));
      } else {
        add(param(n + ".D", "N.m", "Flexural rigidity", ParameterField::D, k));
      }
      if (b.kind == BodyKind::Plate) add(param(n + ".poisson", "", "Poisson's ratio", ParameterField::Poisson, k));
      add(param(n + ".damping", "", "Modal damping ratio", ParameterField::Damping, k));
      if (model.spacecraft().thermalOn(b))
        add(param(n + ".thermal_length", "m", "Thermal reference length l* (Eqs. 2.16, 2.19)", ParameterField::ThermalLength, k));
    }
    if (b.deploy.active) {
      add(param(n + ".deploy.from_length", "m", "Length before the deployment", ParameterField::DeployFrom, k));
      add(param(n + ".deploy.to_length", "m", "Length after the deployment", ParameterField::DeployTo, k));
      add(param(n + ".deploy.start", "s", "Deployment start time", ParameterField::DeployStart, k));
      add(param(n + ".deploy.duration", "s", "Deployment duration", ParameterField::DeployDuration, k));
    }
    if (b.slew.active && !b.slew.table) {
      add(param(n + ".slew.angle", "rad", "Slew amplitude (Eq. 4.4)", ParameterField::SlewAngle, k));
      add(param(n + ".slew.duration", "s", "Slew period (Eq. 4.4)", ParameterField::SlewDuration, k));
      add(param(n + ".slew.start", "s", "Slew start time", ParameterField::SlewStart, k));
    }
  }
  Spacecraft sc = model.spacecraft();
  for (Variable& v : vars_)
    if (v.binding == Binding::Parameter) v.start = parameter(sc, v);
  for (const Variable& v : SolverSettings{}.variables()) add(v);
}

void VariableTable::addDependencies(const Model& model) {
  std::vector<int> allStates, positions, allInputs, modal, allParams, orbitParams, attitudeStates;
  const int na = model.attitudeCount();  // attitude coordinates: 3 angles or 4 quaternion components
  for (int i = 0; i < nq_ + n_; ++i) allStates.push_back(firstState_ + i);
  for (int i = 0; i < nq_; ++i) positions.push_back(firstState_ + i);
  for (int i = 0; i < inputCount_; ++i) allInputs.push_back(firstInput_ + i);
  for (int i = na; i < nq_; ++i) modal.push_back(firstState_ + i);
  for (int i = 0; i < na; ++i) attitudeStates.push_back(firstState_ + i);
  for (int vr = 0; vr < static_cast<int>(vars_.size()); ++vr)
    if (vars_[vr].binding == Binding::Parameter) {
      allParams.push_back(vr);
      const ParameterField f = vars_[vr].field;
      if (f == ParameterField::Period || f == ParameterField::Eccentricity || f == ParameterField::TrueAnomalyStart)
        orbitParams.push_back(vr);
    }
  auto join = [](std::vector<int> a, const std::vector<int>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  const int rate0 = firstState_ + nq_;
  // Thermal shapes follow the sun (Eq. 2.17): the deformation then depends on the attitude too.
  bool thermal = false;
  for (int k = 0; k < model.bodyCount(); ++k) thermal = thermal || model.body(k).thermalCount() > 0;
  for (Variable& v : vars_) {
    std::vector<int> extraParams = allParams;
    if (v.binding == Binding::Derivative) {
      if (v.index < na && model.quaternion()) {  // 1/2 q ⊗ omega
        v.dependencies = join(attitudeStates, {rate0, rate0 + 1, rate0 + 2});
        extraParams.clear();
      } else if (v.index < nq_) {
        v.dependencies = {rate0 + v.index - (nq_ - n_)};  // der(q) = q_dot
        extraParams.clear();
      } else {
        v.dependencies = join(allStates, allInputs);
      }
    } else if (v.binding == Binding::Output) {
      switch (v.output) {
        case OutputKind::TrueAnomaly:
        case OutputKind::OrbitCount: v.dependencies = {}; extraParams = orbitParams; break;
        case OutputKind::AttitudeAngle: v.dependencies = attitudeStates; extraParams.clear(); break;
        case OutputKind::AngularVelocity:
          // Eq. (3.11): x: roll, yaw, pitch_d, roll_d; y: roll, pitch_d, yaw_d; z as x. Quaternion: omega itself.
          if (model.quaternion()) v.dependencies = {rate0 + v.i};
          else
            v.dependencies = v.i == 1 ? std::vector<int>{firstState_ + 1, rate0, rate0 + 2}
                                      : std::vector<int>{firstState_ + 1, firstState_ + 2, rate0, rate0 + 1};
          extraParams.clear();
          break;
        case OutputKind::AngularAcceleration:
        case OutputKind::AngularAccelerationMicroG:
        case OutputKind::CentreAcceleration:
        case OutputKind::SlewTorque:
        case OutputKind::SlewPower: v.dependencies = join(allStates, allInputs); break;
        case OutputKind::SunCosine: v.dependencies = chainStates(model, firstState_, model.joint(v.index).parent); break;
        case OutputKind::SlewAngle:
        case OutputKind::Eclipse:
        case OutputKind::Altitude:
        case OutputKind::Density:
        case OutputKind::DeployLength: v.dependencies = {}; break;
        case OutputKind::SolarTorque:
        case OutputKind::DragTorque: v.dependencies = positions; break;
        case OutputKind::FltMass: v.dependencies = positions; break;
        case OutputKind::FltForce: v.dependencies = allStates; break;
        case OutputKind::Pointing: {
          const auto& pt = model.spacecraft().pointing;
          v.dependencies = pt.fromCentreOfMass ? positions : chainStates(model, firstState_, pt.tip);
          break;
        }
        case OutputKind::TipY:
        case OutputKind::TipZ:
        case OutputKind::PlateTip:
        case OutputKind::TipElasticY:
        case OutputKind::TipElasticZ:
        case OutputKind::PlateTipElastic: {
          const BodyModel& bm = model.body(v.index);
          const int row = tipRow(v.output);
          for (int r = 0; r < bm.modeCount(); ++r)
            if (std::abs(bm.tipShape()(row, r)) > 1e-12)
              v.dependencies.push_back(firstState_ + model.configurationOffset(v.index) + r);
          // the thermal part follows the body's orientation to the sun and its l* and length
          const bool thermalPart = bm.thermalCount() > 0 && !elasticTip(v.output);
          if (thermalPart) v.dependencies = join(v.dependencies, chainStates(model, firstState_, model.joint(v.index).parent));
          if (!thermalPart) extraParams.clear();
          break;
        }
        case OutputKind::NodeDisplacement: {
          const ModalData& fe = model.body(v.index).feModel();
          for (int r = 0; r < model.body(v.index).modeCount(); ++r)
            if (fe.shapes[v.j](v.i, r) != 0.0) v.dependencies.push_back(firstState_ + model.offset(v.index) + r);
          extraParams.clear();
          break;
        }
        case OutputKind::CentreOfMassShift:
        case OutputKind::SystemInertia: v.dependencies = thermal ? positions : modal; break;
        default: v.dependencies = allStates; break;
      }
    } else {
      continue;
    }
    v.initialDependencies = join(v.dependencies, extraParams);
  }
}

double& parameter(Spacecraft& sc, const Variable& v) {
  OrbitElements& o = sc.orbit;
  switch (v.field) {
    case ParameterField::Period: return o.period;
    case ParameterField::Eccentricity: return o.eccentricity;
    case ParameterField::TrueAnomalyStart: return o.trueAnomalyStart;
    case ParameterField::AscendingNode: return o.ascendingNode;
    case ParameterField::Inclination: return o.inclination;
    case ParameterField::PerigeeArgument: return o.perigeeArgument;
    default: break;
  }
  BodySpec& b = sc.bodies.at(v.index);
  switch (v.field) {
    case ParameterField::Mass: return b.mass;
    case ParameterField::Inertia: return b.inertia(v.i, v.j);
    case ParameterField::CentreOfMass: return b.cm(v.i);
    case ParameterField::Attach: return b.attach(v.i);
    case ParameterField::Orientation: return b.orientation(v.i);
    case ParameterField::Length: return b.length;
    case ParameterField::Width: return b.width;
    case ParameterField::Frequency: return b.frequency;
    case ParameterField::EIy: return b.EI_y;
    case ParameterField::EIz: return b.EI_z;
    case ParameterField::D: return b.D;
    case ParameterField::Poisson: return b.poisson;
    case ParameterField::Damping: return b.damping;
    case ParameterField::ThermalLength: return b.thermalLength;
    case ParameterField::SlewAngle: return b.slew.angle;
    case ParameterField::SlewDuration: return b.slew.duration;
    case ParameterField::SlewStart: return b.slew.start;
    case ParameterField::DeployFrom: return b.deploy.fromLength;
    case ParameterField::DeployTo: return b.deploy.toLength;
    case ParameterField::DeployStart: return b.deploy.start;
    case ParameterField::DeployDuration: return b.deploy.duration;
    default: throw std::logic_error("unknown parameter field of " + v.name);
  }
}

template <class S>
S outputValue(const Model& model, const DataT<S>& d, const Variable& v) {
  using Vector3 = Vec3<S>;
  switch (v.output) {
    case OutputKind::TrueAnomaly: return d.orbit.theta;
    case OutputKind::OrbitCount: return (d.orbit.theta - model.spacecraft().orbit.trueAnomalyStart) / (2 * kPi);
    case OutputKind::AttitudeAngle: return eulerAngles(d.attitudeMatrix)(v.i);
    case OutputKind::AngularVelocity: return d.omegaLib(v.i);
    case OutputKind::AngularAcceleration: return d.omegaLibDot(v.i);
    case OutputKind::AngularAccelerationMicroG: return d.omegaLibDot(v.i) / kMicroG;
    case OutputKind::CentreAcceleration: {
      const BodyModel& bm = model.body(0);
      return bm.originShape().row(v.i).head(bm.modeCount()).dot(d.qdd.segment(model.offset(0), bm.modeCount())) / kMicroG;
    }
    case OutputKind::SunCosine: return d.body[v.index].C.col(v.i).dot(d.sun);  // (C^T sun)_i, Eq. (2.8)
    case OutputKind::FltMass: return d.fltMass(v.i, v.j);
    case OutputKind::AngularMomentum: return d.angularMomentum(v.i);
    case OutputKind::DeployLength: return d.body[v.index].length;
    case OutputKind::FltForce: return d.fltForce(v.i);
    case OutputKind::SlewAngle:
    case OutputKind::SlewTorque:
    case OutputKind::SlewPower: {
      const auto& slewing = model.slewBodies();
      const int s = static_cast<int>(std::find(slewing.begin(), slewing.end(), v.index) - slewing.begin());
      if (v.output == OutputKind::SlewAngle) return S(d.slewAngle(s));
      return v.output == OutputKind::SlewTorque ? d.slewTorque(s) : S(d.slewTorque(s) * d.qdExt(model.slewColumn(v.index)));
    }
    case OutputKind::Pointing: {
      const auto& pt = model.spacecraft().pointing;
      const BodyStateT<S>& tip = d.body[pt.tip];
      const Vector3 local = model.body(pt.tip).tipPoint() + model.body(pt.tip).tipShape() * tip.zeta;
      const Vector3 origin = pt.fromCentreOfMass ? d.cm : d.body[pt.base].o;
      const Vector3 s = d.attitudeMatrix * (tip.o + tip.C * local - origin);
      const Vector3 error = pt.target - s;  // Eq. (4.5)
      return v.i < 3 ? error(v.i) : error.norm();
    }
    case OutputKind::TipY:
    case OutputKind::TipZ:
    case OutputKind::PlateTip:
    case OutputKind::TipElasticY:
    case OutputKind::TipElasticZ:
    case OutputKind::PlateTipElastic: {
      const BodyModel& bm = model.body(v.index);
      // elastic: the modal columns alone (Eqs. 4.1, 4.2a); total: with the thermal columns (Eqs. 2.17-2.18)
      const int columns = elasticTip(v.output) ? bm.modeCount() : bm.modeCount() + bm.thermalCount();
      return bm.tipShape().row(tipRow(v.output)).head(columns).dot(d.body[v.index].zeta.head(columns));
    }
    case OutputKind::NodeDisplacement: {
      const BodyModel& bm = model.body(v.index);
      return bm.feModel().shapes[v.j].row(v.i).dot(d.body[v.index].zeta.head(bm.modeCount()));
    }
    case OutputKind::CentreOfMassShift: return d.cm(v.i) - model.undeformedCentreOfMass()(v.i);
    case OutputKind::SystemInertia: return d.inertiaSys(v.i, v.j);
    case OutputKind::Eclipse: return S(d.environment.eclipse ? 1.0 : 0.0);
    case OutputKind::Altitude: return S(d.environment.altitude);
    case OutputKind::Density: return S(d.environment.density);
    case OutputKind::SolarTorque: return d.solarTorque(v.i);
    case OutputKind::DragTorque: return d.dragTorque(v.i);
    case OutputKind::EnergyKinetic: return d.kinetic;
    case OutputKind::EnergyPotential: return d.potentialGravity + d.potentialElastic;
    case OutputKind::EnergyJacobi: return d.kinetic2 - d.kinetic0 + d.potentialGravity + d.potentialElastic;
  }
  return 0;
}

template double outputValue(const Model&, const Data&, const Variable&);
template DualNumber outputValue(const Model&, const DataT<DualNumber>&, const Variable&);

}  // namespace orbiflex
