#include "engine/recognition/labelled_dataset.h"

#include <algorithm>

namespace comot {

int64_t LabelledDataset::CountLabel(uint8_t label) const {
  return std::count_if(windows.begin(), windows.end(),
                       [label](const WindowRecord& w) { return w.label == label; }) *
         rows_per_window();
}

void LabelledDataset::Append(const LabelledDataset& other) {
  if (windows.empty() && configurations.empty()) {
    agents = other.agents;
    ticks_per_window = other.ticks_per_window;
  }
  const auto offset = static_cast<int32_t>(configurations.size());
  configurations.insert(configurations.end(), other.configurations.begin(),
                        other.configurations.end());
  for (WindowRecord w : other.windows) {
    if (w.configuration >= 0) w.configuration += offset;
    windows.push_back(w);
  }
  features.insert(features.end(), other.features.begin(), other.features.end());
}

LabelledDataset LabelledDataset::Select(const std::vector<size_t>& window_indices) const {
  LabelledDataset out;
  out.agents = agents;
  out.ticks_per_window = ticks_per_window;
  out.configurations = configurations;
  const size_t width = static_cast<size_t>(rows_per_window()) * kRawFeatureCount;
  out.features.reserve(window_indices.size() * width);
  for (size_t w : window_indices) {
    out.windows.push_back(windows[w]);
    const float* begin = window_rows(w);
    out.features.insert(out.features.end(), begin, begin + width);
  }
  return out;
}

}  // namespace comot
