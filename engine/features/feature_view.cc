#include "engine/features/feature_view.h"

namespace comot {

std::string_view ViewName(FeatureView view) {
  switch (view) {
    case FeatureView::kRaw12:
      return "raw12";
    case FeatureView::kRecognition7:
      return "recognition7";
    default:
      return "recognition";
  }
}

std::optional<FeatureView> ViewFromName(std::string_view name) {
  for (FeatureView view : {FeatureView::kRecognition, FeatureView::kRecognition7, FeatureView::kRaw12}) {
    if (name == ViewName(view)) return view;
  }
  return std::nullopt;
}

int ViewWidth(FeatureView view) {
  switch (view) {
    case FeatureView::kRaw12:
      return kRawFeatureCount;
    case FeatureView::kRecognition7:
      return 7;
    default:
      return kRecognitionFeatureCount;
  }
}

std::vector<std::string> ViewFeatureNames(FeatureView view) {
  if (view == FeatureView::kRaw12) return {kRawFeatureNames.begin(), kRawFeatureNames.end()};
  std::vector<std::string> names = {"speed", "|A|", "cos(v,A)", "|S|", "|C|", "nAC", "nS"};
  if (view == FeatureView::kRecognition) {
    names.insert(names.end(), {"|A|/speed", "nS/nAC", "cos(v,C)", "cos(v,S)"});
  }
  return names;
}

}  // namespace comot
