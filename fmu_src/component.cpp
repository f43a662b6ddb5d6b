#include "component.hpp"

#include <cmath>
#include <fstream>
#include <stdexcept>

#include "controller.hpp"
#include "oscillator.hpp"
#include "plant.hpp"

namespace orbiflex {

void Component::check(const Variable& v, double value) const {
  if (!std::isfinite(value)) throw std::invalid_argument(v.name + " must be finite (got " + std::to_string(value) + ")");
}

std::unique_ptr<Component> makeComponent(const std::string& directory) {
  if (std::ifstream(directory + "controller.json")) return makeController(directory);
  if (std::ifstream(directory + "oscillator.json")) return makeOscillator(directory);
  return std::make_unique<Plant>(readSpacecraft(directory + "spacecraft.json"));
}

}  // namespace orbiflex
