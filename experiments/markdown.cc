#include "experiments/markdown.h"

#include <cstdio>

namespace comot::experiments {

std::string MarkdownFixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

}  // namespace comot::experiments
