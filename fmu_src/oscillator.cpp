#include "oscillator.hpp"

#include "model/constants.hpp"
#include "model/json_file.hpp"

#include <cmath>
#include <stdexcept>

namespace orbiflex {

HarmonicOscillator::HarmonicOscillator(double omega)
    : Controller("oscillator", "Harmonic oscillator x_dd = -omega^2 x (benchmark reference)", 2 * kPi / omega) {
  omega_ = addParameter("omega", "rad/s", "Angular frequency", omega);
  position_ = addState("x", "m", "Position", 1.0, 1.0);
  velocity_ = addState("v", "m/s", "Velocity", 1.0, 0.0);
  finishTable();
}

void HarmonicOscillator::compute(double) {
  dx_[position_] = x_[velocity_];
  dx_[velocity_] = -p_[omega_] * p_[omega_] * x_[position_];
}

void HarmonicOscillator::checkParameter(int, double value) const {
  if (!(value > 0)) throw std::invalid_argument("omega must be > 0 (got " + std::to_string(value) + ")");
}

std::unique_ptr<Component> makeOscillator(const std::string& directory) {
  const std::string file = directory + "oscillator.json";
  const nlohmann::json j = readJsonFile(file);
  const double omega = j.value("omega", 0.0);
  if (!(omega > 0) || !std::isfinite(omega)) throw std::invalid_argument(file + ": omega must be a finite number > 0");
  return std::make_unique<HarmonicOscillator>(omega);
}

}  // namespace orbiflex
