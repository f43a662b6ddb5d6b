// What the FMI entry points (fmi2_api.cpp, fmi3_api.cpp) share and no FMI
// type enters: the FMU's identity token and the FMU state (snapshot) with
// its header, its byte format and its checks (DESIGN §2). Restoring the
// values themselves is Component::restore, which validates them with the
// same checks as a set value.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "component.hpp"

namespace orbiflex {

// FNV-1a, 64 bit, continuing from `hash`: an identity and corruption check, not a cryptographic one.
std::uint64_t fnv1a(const void* data, std::size_t size, std::uint64_t hash = 14695981039346656037ull);

// The FMU's identity, "{8-4-4-4-12}" hexadecimal: a hash of the normalized resources
// (spacecraft.json, controller.json) and the component's variable table. The binary computes it
// at instantiation, orbiflex-describe prints it, and the builder writes it into
// modelDescription.xml as the FMI 2 guid / FMI 3 instantiationToken: one source.
std::string modelToken(const std::string& resourceDirectory, const Component& component);

// An FMU state: a header naming the FMU and the model's structure, the FMI layer's mode
// (opaque here) and Component::save()'s numbers, with a checksum over all of it.
struct FmuState {
  static constexpr std::uint64_t kMagic = 0x4554415453554d46ull;  // "FMUSTATE", little-endian
  static constexpr std::uint32_t kFormatVersion = 1;
  std::uint64_t magic = kMagic;
  std::uint32_t version = kFormatVersion;
  std::string token;              // modelToken() of the FMU that made it
  std::uint32_t stateCount = 0;   // continuous states of the model
  std::uint32_t mode = 0;         // the FMI layer's mode
  std::vector<double> values;     // Component::save()
  std::uint64_t checksum = 0;     // fnv1a of the serialized bytes before it
};

FmuState captureState(const Component& component, const std::string& token, std::uint32_t mode);

// Throws std::invalid_argument, saying what differs, unless `state` is intact (magic, format
// version, checksum) and belongs to this FMU (token) and model structure (state count, number of
// values). `modeCount` bounds the mode.
void checkState(const FmuState& state, const std::string& token, const Component& component, std::uint32_t modeCount);

// Byte format (native byte order, IEEE doubles): u64 magic, u32 version, u32 token length, the
// token's bytes, u32 state count, u32 mode, u32 value count, value count doubles, u64 checksum.
std::vector<unsigned char> serializeState(const FmuState& state);
// The inverse; throws std::invalid_argument for a truncated or overlong buffer or a bad checksum.
FmuState deserializeState(const unsigned char* bytes, std::size_t size);

}  // namespace orbiflex
