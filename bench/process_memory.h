// The benchmark process's resident set size, from /proc/self/status: what "memory stays bounded"
// figures are read from.
#pragma once

#include <fstream>
#include <string>

namespace comot::bench {

inline double RssMiB() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return 0.0;
}

}  // namespace comot::bench
