// The reference FMU of the benchmark (python -m orbiflex.benchmark): a
// 2-state harmonic oscillator x_dd = -omega^2 x behind the same Component and
// FMI layer as the spacecraft, so that its per-call cost is what the FMI
// entry points and the importer's calling convention cost by themselves.
// resources/oscillator.json selects it: {"omega": rad/s}. Not a product FMU.
#pragma once
#include <memory>
#include <string>

#include "controller.hpp"

namespace orbiflex {

class HarmonicOscillator : public Controller {
 public:
  explicit HarmonicOscillator(double omega);

 protected:
  void compute(double t) override;
  void checkParameter(int index, double value) const override;

 private:
  int omega_ = 0, position_ = 0, velocity_ = 0;
};

// From resources/oscillator.json; throws naming the file and the problem.
std::unique_ptr<Component> makeOscillator(const std::string& resourceDirectory);

}  // namespace orbiflex
