// The spacecraft as an FMU component: the equations of motion of model/
// behind the Component interface, with the tunable parameters, the
// constant-rate deployment's time events and the FMU state.
#pragma once
#include <memory>

#include "component.hpp"
#include "model/dynamics.hpp"
#include "model/linearization.hpp"
#include "model/model.hpp"
#include "model/spacecraft.hpp"
#include "model/variables.hpp"

namespace orbiflex {

class Plant : public Component {
 public:
  explicit Plant(const Spacecraft& spacecraft);

  ComponentInfo info() const override;
  const std::vector<Variable>& variables() const override { return variables_->all(); }
  int stateCount() const override { return static_cast<int>(x_.size()); }

  void setStartTime(double startTime) override;
  double startTime() const override { return startTime_; }
  void setTime(double time) override;
  void exitInitialization() override;
  void reset() override;

  double get(const Variable& v) override;
  void set(const Variable& v, double value) override;
  void check(const Variable& v, double value) const override;
  void getStates(double x[]) const override;
  void setStates(const double x[]) override;
  void getDerivatives(double dx[]) override;
  SolverSettings solverSettings() const override { return solver_; }
  EventUpdate newDiscreteStates() override;
  void directionalDerivative(const std::vector<const Variable*>& unknowns, const std::vector<const Variable*>& knowns,
                             const double seed[], double result[]) override;
  std::vector<double> save() const override;
  void restore(const std::vector<double>& state) override;
  std::string takeWarning() override;

  const Model& model() const { return *model_; }
  const Data& data() const { return *data_; }

 private:
  void refreshModel();
  void evaluateModel();
  void watchSingularity();
  double modelTime() const;

  Spacecraft spacecraft_;         // the tunable parameters live here
  Spacecraft initialSpacecraft_;  // for reset()
  std::unique_ptr<Model> model_;
  std::unique_ptr<Data> data_;
  std::unique_ptr<VariableTable> variables_;
  std::unique_ptr<TangentModel> tangent_;  // of the current Model, made by the first directional derivative
  Eigen::VectorXd x_, stateSeed_; // (configuration, speeds), and a direction in it
  Inputs inputs_;
  SolverSettings solver_;
  double time_ = 0, startTime_ = 0;
  double pendingEvent_ = 0;       // next time event (deployment start or stop), since start
  double processedEvent_ = -1;    // the last one whose impulse was applied
  bool initialized_ = false, modelStale_ = false, evaluated_ = false;
  bool nearSingularity_ = false;  // |cos roll| < kSingularityWarning at the last evaluation
  std::string warning_;
};

}  // namespace orbiflex
