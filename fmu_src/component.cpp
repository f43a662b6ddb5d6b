#include "component.hpp"

#include <fstream>

#include "controller.hpp"
#include "plant.hpp"

namespace orbiflex {

std::unique_ptr<Component> makeComponent(const std::string& directory) {
  if (std::ifstream(directory + "controller.json")) return makeController(directory);
  return std::make_unique<Plant>(readSpacecraft(directory + "spacecraft.json"));
}

}  // namespace orbiflex
