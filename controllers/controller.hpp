// Common ground of the controller FMUs: a variable table of inputs,
// parameters, outputs and (optionally) continuous states held as plain
// numbers, and the FMU-state bookkeeping. A controller only says how its
// outputs (and state derivatives) follow from them: compute().
#pragma once
#include <string>
#include <vector>

#include "component.hpp"

namespace orbiflex {

class Controller : public Component {
 public:
  Controller(std::string name, std::string description, double stopTime);

  ComponentInfo info() const override { return info_; }
  const std::vector<Variable>& variables() const override { return vars_; }
  int stateCount() const override { return static_cast<int>(x_.size()); }

  void setStartTime(double startTime) override;
  double startTime() const override { return startTime_; }
  void setTime(double time) override;
  void exitInitialization() override;
  void reset() override;

  double get(const Variable& v) override;
  void set(const Variable& v, double value) override;
  void getStates(double x[]) const override;
  void setStates(const double x[]) override;
  void getDerivatives(double dx[]) override;
  SolverSettings solverSettings() const override { return solver_; }
  void directionalDerivative(const std::vector<const Variable*>&, const std::vector<const Variable*>&, const double[],
                             double[]) override;
  std::vector<double> save() const override;
  void restore(const std::vector<double>& state) override;

  // Sets a parameter's start value by name (the controller's resources); throws for an unknown name.
  void setParameter(const std::string& name, double value);

 protected:
  // Table building; each returns the index into u_, p_, y_ or x_.
  int addInput(const std::string& name, const std::string& unit, const std::string& description);
  int addParameter(const std::string& name, const std::string& unit, const std::string& description, double start);
  int addOutput(const std::string& name, const std::string& unit, const std::string& description);
  int addState(const std::string& name, const std::string& unit, const std::string& description, double nominal,
               double start);
  // Adds one variable per axis with add(0), add(1), add(2); returns the first one's index.
  template <class Add>
  static int perAxis(Add&& add) {
    const int first = add(0);
    add(1);
    add(2);
    return first;
  }
  // Fills dependencies once the table is complete: every output on every
  // input and state, every derivative on the states only.
  void finishTable();

  // y_ (and dx_) from u_, p_, x_ at the time since the start.
  virtual void compute(double t) = 0;
  // Throws std::invalid_argument naming the parameter if p_[index] = value is not allowed.
  virtual void checkParameter(int index, double value) const = 0;
  const std::string& parameterName(int index) const;
  // Called when a parameter changed (rebuild what depends on it).
  virtual void parametersChanged() {}

  std::vector<double> u_, p_, y_, x_, dx_;
  std::vector<double> initialParameters_, initialStates_;

 private:
  void ensureComputed();
  ComponentInfo info_;
  std::vector<Variable> vars_;
  SolverSettings solver_;
  double time_ = 0, startTime_ = 0;
  bool initialized_ = false, computed_ = false;
};

// The controller FMU whose resources/controller.json names it (type flt,
// qolc or pd); throws naming the file and the problem.
std::unique_ptr<Component> makeController(const std::string& resourceDirectory);

}  // namespace orbiflex
