#include "engine/features/feature_view.h"

namespace comot {

std::string_view ViewName(FeatureView view) {
  return view == FeatureView::kRaw12 ? "raw12" : "recognition";
}

std::optional<FeatureView> ViewFromName(std::string_view name) {
  if (name == "recognition") return FeatureView::kRecognition;
  if (name == "raw12") return FeatureView::kRaw12;
  return std::nullopt;
}

int ViewWidth(FeatureView view) {
  return view == FeatureView::kRaw12 ? kRawFeatureCount : kRecognitionFeatureCount;
}

std::vector<std::string> ViewFeatureNames(FeatureView view) {
  if (view == FeatureView::kRaw12) return {kRawFeatureNames.begin(), kRawFeatureNames.end()};
  return {"speed", "|A|", "cos(v,A)", "|S|", "|C|", "nAC", "nS"};
}

}  // namespace comot
