#include "experiments/paper_reference.h"

#include <map>

namespace comot::experiments {

PaperRecognition PaperTable3(std::string_view platform) {
  if (platform == "pioneer") return {"98.12 ± 0.68 %, 0.96 ± 0.17, 0.99 ± 0.01", "99.65 ± 0.22 %, 0.98 ± 0.12, 0.99 ± 0.01"};
  return {"93.25 ± 2.28 %, 0.90 ± 0.25, 0.92 ± 0.41", "100.00 ± 0.00 %, 1.00 ± 0.00, 1.00 ± 0.00"};
}

std::string PaperTunedReward(std::string_view platform, Extraction e) {
  if (platform == "pioneer") {
    return e == Extraction::kNone ? "353.61 ± 31.30" : e == Extraction::kOneShot ? "465.12 ± 4.64" : "478.16 ± 4.62";
  }
  return e == Extraction::kNone ? "not possible" : e == Extraction::kOneShot ? "389 ± 6.88" : "419.75 ± 5.91";
}

std::optional<std::pair<double, double>> PaperCoverage(std::string_view preset) {
  static const std::map<std::string, std::pair<double, double>, std::less<>> table = {
      {"PR1", {92, 3.91}}, {"PR2", {100, 3.21}}, {"PR3", {92, 4.30}}, {"PR4", {86, 3.21}},
      {"PR5", {90, 4.50}}, {"PR6", {96, 4.54}}, {"SR1", {92, 0.25}}, {"SR2", {100, 0.26}},
      {"SR3", {100, 0.22}}, {"SR4", {88, 0.26}}, {"SR5", {97, 0.24}}, {"SR6", {97, 0.26}}};
  const auto it = table.find(preset);
  if (it == table.end()) return std::nullopt;
  return it->second;
}

}  // namespace comot::experiments
