// resources/controller.json -> the controller component. Written by the
// harness (orbiflex build --controller): {"type": "flt" | "qolc" | "pd",
// "orbital_rate": rad/s, "parameters": {name: start value}, and for pd
// "inertia": [I_x, I_y, I_z] kg m^2, "bandwidth": rad/s, "torque_max": N m}.
#include <cmath>
#include <stdexcept>

#include "controller.hpp"
#include "feedback_linearization.hpp"
#include "model/constants.hpp"
#include "model/json_file.hpp"
#include "model/spacecraft.hpp"
#include "pd_attitude.hpp"

namespace orbiflex {

namespace {

double positive(const nlohmann::json& j, const std::string& key, const std::string& file) {
  if (!j.contains(key) || !j.at(key).is_number() || !(j.at(key).get<double>() > 0) ||
      !std::isfinite(j.at(key).get<double>()))
    throw std::invalid_argument(file + ": " + key + " must be a finite number > 0");
  return j.at(key).get<double>();
}

}  // namespace

std::unique_ptr<Component> makeController(const std::string& directory) {
  const std::string file = directory + "controller.json";
  const nlohmann::json j = readJsonFile(file);
  const std::string type = j.value("type", "");
  std::unique_ptr<Controller> controller;
  if (type == "flt") {
    controller = std::make_unique<FeedbackLinearization>(positive(j, "orbital_rate", file));
  } else if (type == "qolc") {
    controller = std::make_unique<QuasiOpenLoop>(readSpacecraft(directory + "spacecraft.json"));
  } else if (type == "pd") {
    if (!j.contains("inertia") || !j.at("inertia").is_array() || j.at("inertia").size() != 3)
      throw std::invalid_argument(file + ": inertia must be three moments of inertia [kg m^2]");
    Eigen::Vector3d inertia;
    for (int i = 0; i < 3; ++i) {
      const nlohmann::json& value = j.at("inertia").at(i);
      if (!value.is_number() || !(value.get<double>() > 0) || !std::isfinite(value.get<double>()))
        throw std::invalid_argument(file + ": inertia must be three finite moments of inertia > 0 [kg m^2]");
      inertia(i) = value.get<double>();
    }
    controller = std::make_unique<PdAttitude>(inertia, positive(j, "bandwidth", file), positive(j, "torque_max", file),
                                              2 * kPi / positive(j, "orbital_rate", file));
  } else {
    throw std::invalid_argument(file + ": type must be flt, qolc or pd (got '" + type + "')");
  }
  const nlohmann::json parameters = j.value("parameters", nlohmann::json::object());
  for (const auto& [name, value] : parameters.items()) {
    if (!value.is_number()) throw std::invalid_argument(file + ": parameter " + name + " must be a number");
    try {
      controller->setParameter(name, value.get<double>());
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(file + ": " + e.what());
    }
  }
  return controller;
}

}  // namespace orbiflex
