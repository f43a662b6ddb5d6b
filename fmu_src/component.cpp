#include "component.hpp"

#include <fstream>

#include "controller.hpp"
#include "oscillator.hpp"
#include "plant.hpp"

namespace orbiflex {

std::unique_ptr<Component> makeComponent(const std::string& directory) {
  if (std::ifstream(directory + "controller.json")) return makeController(directory);
  if (std::ifstream(directory + "oscillator.json")) return makeOscillator(directory);
  return std::make_unique<Plant>(readSpacecraft(directory + "spacecraft.json"));
}

}  // namespace orbiflex
