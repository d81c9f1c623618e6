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
  agent_labels.insert(agent_labels.end(), other.agent_labels.begin(), other.agent_labels.end());
}

LabelledDataset LabelledDataset::Select(const std::vector<size_t>& window_indices) const {
  LabelledDataset out;
  out.agents = agents;
  out.ticks_per_window = ticks_per_window;
  out.configurations = configurations;
  const size_t width = static_cast<size_t>(rows_per_window()) * kRawFeatureCount;
  const auto per_window = static_cast<size_t>(rows_per_window());
  const bool labelled = !agent_labels.empty();
  out.features.reserve(window_indices.size() * width);
  if (labelled) out.agent_labels.reserve(window_indices.size() * per_window);
  for (size_t w : window_indices) {
    out.windows.push_back(windows[w]);
    const float* begin = window_rows(w);
    out.features.insert(out.features.end(), begin, begin + width);
    if (labelled) {
      const auto first = agent_labels.begin() + static_cast<long>(w * per_window);
      out.agent_labels.insert(out.agent_labels.end(), first, first + static_cast<long>(per_window));
    }
  }
  return out;
}

}  // namespace comot
