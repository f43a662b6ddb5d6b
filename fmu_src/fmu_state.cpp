#include "fmu_state.hpp"

#include "model/json_file.hpp"

#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace orbiflex {

std::uint64_t fnv1a(const void* data, std::size_t size, std::uint64_t hash) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) hash = (hash ^ p[i]) * 1099511628211ull;
  return hash;
}

namespace {

// The resource file's JSON re-serialized (keys sorted, no whitespace), or "" when absent.
std::string normalizedJson(const std::string& path) {
  try {
    return readJsonFile(path).dump();
  } catch (const std::invalid_argument&) {
    return "";  // absent (makeComponent has already refused a malformed file)
  }
}

// 16 hexadecimal digits.
std::string hex(std::uint64_t value) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(value));
  return buffer;
}

// Writes and reads the fields of the byte format in order.
struct Writer {
  std::vector<unsigned char> bytes;
  template <class T>
  void put(const T& value) {
    const auto* p = reinterpret_cast<const unsigned char*>(&value);
    bytes.insert(bytes.end(), p, p + sizeof(T));
  }
};

struct Reader {
  const unsigned char* bytes;
  std::size_t size, at = 0;
  template <class T>
  T get(const char* what) {
    if (size - at < sizeof(T))
      throw std::invalid_argument("serialized FMU state is truncated (" + std::to_string(size) + " bytes, ends in the " +
                                  what + ")");
    T value;
    std::memcpy(&value, bytes + at, sizeof(T));
    at += sizeof(T);
    return value;
  }
};

// Everything the checksum covers: the byte format without its last field.
std::vector<unsigned char> body(const FmuState& s) {
  Writer w;
  w.put(s.magic);
  w.put(s.version);
  w.put(static_cast<std::uint32_t>(s.token.size()));
  w.bytes.insert(w.bytes.end(), s.token.begin(), s.token.end());
  w.put(s.stateCount);
  w.put(s.mode);
  w.put(static_cast<std::uint32_t>(s.values.size()));
  for (double v : s.values) w.put(v);
  return w.bytes;
}

std::uint64_t checksumOf(const FmuState& s) {
  const std::vector<unsigned char> b = body(s);
  return fnv1a(b.data(), b.size());
}

}  // namespace

std::string modelToken(const std::string& directory, const Component& component) {
  std::string text = "orbiflex-token-1\n" + normalizedJson(directory + "spacecraft.json") + "\n" +
                     normalizedJson(directory + "controller.json") + "\n";
  for (const Variable& v : component.variables())
    text += v.name + "|" + v.causality + "|" + v.variability + "|" + v.initial + "|" + v.unit + "\n";
  const std::uint64_t a = fnv1a(text.data(), text.size());
  const std::uint64_t b = fnv1a(text.data(), text.size(), a ^ 0x9e3779b97f4a7c15ull);  // a second, independent word
  const std::string h = hex(a) + hex(b);
  return "{" + h.substr(0, 8) + "-" + h.substr(8, 4) + "-" + h.substr(12, 4) + "-" + h.substr(16, 4) + "-" + h.substr(20) + "}";
}

FmuState captureState(const Component& component, const std::string& token, std::uint32_t mode) {
  FmuState s;
  s.token = token;
  s.stateCount = static_cast<std::uint32_t>(component.stateCount());
  s.mode = mode;
  s.values = component.save();
  s.checksum = checksumOf(s);
  return s;
}

void checkState(const FmuState& s, const std::string& token, const Component& component, std::uint32_t modeCount) {
  if (s.magic != FmuState::kMagic) throw std::invalid_argument("it is not an FMU state of an orbiflex FMU");
  if (s.version != FmuState::kFormatVersion)
    throw std::invalid_argument("its format version is " + std::to_string(s.version) + ", this FMU reads version " +
                                std::to_string(FmuState::kFormatVersion));
  if (s.checksum != checksumOf(s)) throw std::invalid_argument("its checksum does not match its content (corrupted)");
  if (s.token != token)
    throw std::invalid_argument("it belongs to another FMU (token " + s.token + ", this FMU is " + token + ")");
  const std::size_t values = component.save().size();
  if (s.stateCount != static_cast<std::uint32_t>(component.stateCount()) || s.values.size() != values)
    throw std::invalid_argument("its structure (" + std::to_string(s.stateCount) + " states, " +
                                std::to_string(s.values.size()) + " values) is not this model's (" +
                                std::to_string(component.stateCount()) + " states, " + std::to_string(values) + " values)");
  if (s.mode >= modeCount) throw std::invalid_argument("its mode " + std::to_string(s.mode) + " does not exist");
}

std::vector<unsigned char> serializeState(const FmuState& s) {
  std::vector<unsigned char> bytes = body(s);
  Writer w{std::move(bytes)};
  w.put(s.checksum);
  return w.bytes;
}

FmuState deserializeState(const unsigned char* bytes, std::size_t size) {
  Reader r{bytes, size};
  FmuState s;
  s.magic = r.get<std::uint64_t>("header");
  if (s.magic != FmuState::kMagic) throw std::invalid_argument("the bytes are not a serialized orbiflex FMU state");
  s.version = r.get<std::uint32_t>("header");
  const auto tokenLength = r.get<std::uint32_t>("header");
  if (size - r.at < tokenLength) throw std::invalid_argument("serialized FMU state is truncated (in its token)");
  s.token.assign(reinterpret_cast<const char*>(bytes + r.at), tokenLength);
  r.at += tokenLength;
  s.stateCount = r.get<std::uint32_t>("header");
  s.mode = r.get<std::uint32_t>("header");
  const auto count = r.get<std::uint32_t>("header");
  if ((size - r.at) / sizeof(double) < count) throw std::invalid_argument("serialized FMU state is truncated (in its values)");
  s.values.resize(count);
  for (double& v : s.values) v = r.get<double>("values");
  s.checksum = r.get<std::uint64_t>("checksum");
  if (r.at != size)
    throw std::invalid_argument("serialized FMU state has " + std::to_string(size - r.at) +
                                " bytes after its end (" + std::to_string(r.at) + " bytes)");
  return s;
}

}  // namespace orbiflex
