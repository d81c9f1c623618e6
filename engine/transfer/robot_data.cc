#include "engine/transfer/robot_data.h"

#include "engine/features/temporal_features.h"

namespace comot {

size_t RobotBehaviour::rows() const { return raw_rows.size() / kRawFeatureCount; }

int RobotDataset::random_count() const {
  int n = 0;
  for (const RobotBehaviour& b : behaviours) n += b.collective ? 0 : 1;
  return n;
}

int RobotDataset::collective_count() const { return static_cast<int>(behaviours.size()) - random_count(); }

FeatureTable ConfigurationTable(const RobotDataset& data, std::vector<uint8_t>* labels) {
  FeatureTable table{{kParamNames.begin(), kParamNames.end()}, {}};
  for (const RobotBehaviour& b : data.behaviours) {
    table.values.insert(table.values.end(), b.params.values.begin(), b.params.values.end());
    if (labels) labels->push_back(b.collective ? 1 : 0);
  }
  return table;
}

FeatureTable FeatureRowTable(const RobotDataset& data, FeatureView view, std::vector<uint8_t>* labels) {
  const int width = ViewWidth(view);
  FeatureTable table{ViewFeatureNames(view), {}};
  for (const RobotBehaviour& b : data.behaviours) {
    const size_t first = table.values.size();
    table.values.resize(first + b.rows() * static_cast<size_t>(width));
    for (size_t r = 0; r < b.rows(); ++r) {
      ProjectRow(view, b.raw_rows.data() + r * kRawFeatureCount, table.values.data() + first + r * width);
    }
    if (labels) labels->insert(labels->end(), b.rows(), b.collective ? 1 : 0);
  }
  return table;
}

}  // namespace comot
