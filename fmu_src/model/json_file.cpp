#include "json_file.hpp"

#include <fstream>
#include <stdexcept>

namespace orbiflex {

nlohmann::json readJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot open " + path);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(path + ": malformed JSON: " + e.what());
  }
}

}  // namespace orbiflex
