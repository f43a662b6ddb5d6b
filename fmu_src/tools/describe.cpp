// orbiflex-describe RESOURCE_DIRECTORY: prints the variable table of the FMU
// component whose resources are there (spacecraft.json, and controller.json
// for a controller) as JSON — the single source of modelDescription.xml — or
// the configuration error.
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "../component.hpp"

int main(int argc, char** argv) {
  using namespace orbiflex;
  if (argc != 2) {
    std::cerr << "usage: orbiflex-describe RESOURCE_DIRECTORY\n";
    return 2;
  }
  try {
    std::string directory = argv[1];
    if (directory.back() != '/') directory += '/';
    const auto component = makeComponent(directory);
    const ComponentInfo info = component->info();
    nlohmann::json out;
    out["name"] = info.name;
    out["description"] = info.description;
    out["period"] = info.stopTime;
    out["output_interval"] = info.outputInterval;
    out["provides_directional_derivative"] = info.providesDirectionalDerivative;
    out["states"] = component->stateCount();
    nlohmann::json vars = nlohmann::json::array();
    for (std::size_t vr = 0; vr < component->variables().size(); ++vr) {
      const Variable& v = component->variables()[vr];
      nlohmann::json j{{"vr", vr}, {"name", v.name}, {"description", v.description}, {"causality", v.causality},
                       {"variability", v.variability}, {"initial", v.initial}, {"unit", v.unit}};
      if (std::isfinite(v.start)) j["start"] = v.start;
      if (std::isfinite(v.nominal)) j["nominal"] = v.nominal;
      if (v.derivativeOf >= 0) j["derivative_of"] = v.derivativeOf;
      if (v.binding == Binding::State) j["dependencies"] = {vr};  // a state as an output is itself
      if (v.binding == Binding::Output || v.binding == Binding::Derivative) {
        j["dependencies"] = v.dependencies;
        j["initial_dependencies"] = v.initialDependencies;
      }
      vars.push_back(j);
    }
    out["variables"] = vars;
    std::cout << out.dump(1) << "\n";
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
