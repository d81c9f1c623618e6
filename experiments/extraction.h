// How a platform's transfer library is extracted (§3.3): none (robot values read as boid values, the
// paper's "no transfer" baseline), one-shot from the Table 1–2 presets (Fig. 3) or grown iteratively
// from the random presets only (Fig. 4). Shared by the paper's experiments and the outcome
// experiment.
#pragma once

#include <string>

namespace comot::experiments {

enum class Extraction { kNone, kOneShot, kIterative };
std::string ExtractionName(Extraction extraction);  // "no transfer" / "one-shot" / "iterative"

}  // namespace comot::experiments
