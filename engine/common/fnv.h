// FNV-1a 64: the content hash artefacts carry (knowledge base, source statistics, libraries) so
// anything built on one can check it is used with the same one. Not cryptographic; it detects
// edits and mix-ups, not attacks.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace comot {

inline uint64_t Fnv1a(std::string_view bytes, uint64_t hash = 0xcbf29ce484222325ULL) {
  for (unsigned char c : bytes) {
    hash ^= c;
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

inline std::string HashHex(uint64_t hash) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(hash));
  return buffer;
}

}  // namespace comot
