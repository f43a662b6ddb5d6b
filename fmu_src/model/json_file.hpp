// A JSON resource file (resources/spacecraft.json, controller.json, oscillator.json), read whole.
// nlohmann::json's parser is instantiated here alone: it is the dearest template of the build
// (about 4 s of compilation per translation unit at -O2, 18 s under the sanitizers).
#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace orbiflex {

// The file's contents; std::invalid_argument naming the path if it cannot be opened or is not JSON.
nlohmann::json readJsonFile(const std::string& path);

}  // namespace orbiflex
