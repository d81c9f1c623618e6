#include "experiments/extraction.h"

namespace comot::experiments {

std::string ExtractionName(Extraction extraction) {
  switch (extraction) {
    case Extraction::kNone: return "no transfer";
    case Extraction::kOneShot: return "one-shot";
    case Extraction::kIterative: return "iterative";
  }
  return "no transfer";
}

}  // namespace comot::experiments
