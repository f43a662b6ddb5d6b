// What the FMI 2 and FMI 3 entry points (fmi2_api.cpp, fmi3_api.cpp) share,
// with no FMI type: the argument checks, the resource location, the log
// categories and the FMU state an importer hands in. Each check throws
// FmiError; the entry point logs it with its own name and answers Error.
#pragma once
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <stdexcept>
#include <string>

#include "component.hpp"
#include "fmu_state.hpp"

namespace orbiflex {

struct FmiError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// modelDescription.xml's LogCategories (model_description/generate.py).
inline const char* const kLogCategories[] = {"logStatusError", "logStatusWarning", "logAll"};

inline void requireLogCategory(const char* name) {
  if (std::none_of(std::begin(kLogCategories), std::end(kLogCategories),
                   [&](const char* k) { return std::strcmp(k, name) == 0; }))
    throw FmiError(std::string("log category ") + name + " does not exist");
}

// A pointer argument that must not be NULL, or an array that must not be NULL when it has n > 0 entries.
inline void requirePointer(const void* p, const char* argument) {
  if (!p) throw FmiError(std::string("argument ") + argument + " is NULL");
}
inline void requireArray(const void* p, const char* argument, std::size_t n, const char* count) {
  if (!p && n > 0) throw FmiError(std::string("argument ") + argument + " is NULL with " + count + " = " + std::to_string(n));
}

// The resources directory, with a trailing '/', from a file URI (FMI 2: file:///…, percent-encoded)
// or a path (FMI 3).
inline std::string resourceDirectory(const char* location) {
  std::string s = location;
  const bool uri = s.rfind("file:", 0) == 0;
  if (s.rfind("file://", 0) == 0) {
    s = s.substr(7);
    if (s.rfind("localhost/", 0) == 0) s = s.substr(9);
  } else if (uri) {
    s = s.substr(5);
  }
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (uri && s[i] == '%' && i + 2 < s.size()) {
      out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += s[i];
    }
  }
  if (!out.empty() && out.back() != '/') out += '/';
  return out;
}

inline const Variable& variableAt(const Component& component, std::uint64_t vr) {
  const auto& all = component.variables();
  if (vr >= all.size())
    throw FmiError("value reference " + std::to_string(vr) + " does not exist (the model has " +
                   std::to_string(all.size()) + " variables)");
  return all[vr];
}

inline void requireStateCount(const Component& component, const char* what, std::size_t n) {
  const auto expected = static_cast<std::size_t>(component.stateCount());
  if (n != expected) throw FmiError("expected " + std::to_string(expected) + " " + what + " (got " + std::to_string(n) + ")");
}

// An FMU state an importer hands in: one of this FMU's (fmu_state.hpp), else FmiError saying why.
inline FmuState& importedState(void* state, const std::string& token, const Component& component,
                               std::uint32_t modeCount, const char* argument) {
  requirePointer(state, argument);
  auto& s = *static_cast<FmuState*>(state);
  try {
    checkState(s, token, component, modeCount);
  } catch (const std::invalid_argument& e) {
    throw FmiError(std::string(argument) + " is refused: " + e.what());
  }
  return s;
}

}  // namespace orbiflex
