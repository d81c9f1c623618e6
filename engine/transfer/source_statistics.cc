#include "engine/transfer/source_statistics.h"

#include <cmath>

#include "engine/common/fnv.h"
#include "engine/platform/swarm_params.h"

namespace comot {
namespace {

constexpr std::string_view kFormat = "comot.source_statistics.v1";
constexpr FeatureView kViews[] = {FeatureView::kRecognition, FeatureView::kRecognition7, FeatureView::kRaw12};

nlohmann::json SetToJson(const DistributionSet& set) {
  nlohmann::json features = nlohmann::json::array();
  for (const FeatureDistribution& d : set.features) {
    // Unweighted summaries hold whole rows per bin: stored as counts they are compact and exact.
    std::vector<int64_t> counts;
    for (double m : d.mass) counts.push_back(std::llround(m * d.count));
    features.push_back({{"count", d.count}, {"mean", d.stats.mean}, {"mean_abs", d.stats.mean_abs},
                        {"sd", d.stats.sd}, {"min", d.stats.min}, {"max", d.stats.max},
                        {"lo", d.lo}, {"hi", d.hi}, {"counts", counts}});
  }
  return {{"names", set.names}, {"features", features}};
}

Result<DistributionSet> SetFromJson(const nlohmann::json& json, std::string_view where) {
  const auto bad = [&](const std::string& what) {
    return Status::InvalidArgument("source statistics: " + std::string(where) + ": " + what);
  };
  if (!json.is_object() || !json.contains("names") || !json.contains("features") ||
      !json["names"].is_array() || !json["features"].is_array() || json["names"].size() != json["features"].size()) {
    return bad("expected matching 'names' and 'features' arrays");
  }
  DistributionSet set;
  for (const auto& name : json["names"]) {
    if (!name.is_string()) return bad("feature names must be strings");
    set.names.push_back(name.get<std::string>());
  }
  for (const auto& f : json["features"]) {
    FeatureDistribution d;
    for (const char* key : {"count", "mean", "mean_abs", "sd", "min", "max", "lo", "hi"}) {
      if (!f.contains(key) || !f[key].is_number() || !std::isfinite(f[key].get<double>())) {
        return bad(std::string("field '") + key + "' must be a finite number");
      }
    }
    d.count = f["count"].get<double>();
    d.stats = {f["mean"].get<double>(), f["mean_abs"].get<double>(), f["sd"].get<double>(), f["min"].get<double>(),
               f["max"].get<double>()};
    d.lo = f["lo"].get<double>();
    d.hi = f["hi"].get<double>();
    if (!(d.count > 0.0) || !f.contains("counts") || !f["counts"].is_array() || f["counts"].size() < 2) {
      return bad("each feature needs a positive count and at least 2 bin counts");
    }
    double total = 0.0;
    for (const auto& c : f["counts"]) {
      if (!c.is_number_integer() || c.get<int64_t>() < 0) return bad("bin counts must be non-negative integers");
      d.mass.push_back(static_cast<double>(c.get<int64_t>()) / d.count);
      total += static_cast<double>(c.get<int64_t>());
    }
    if (total != d.count) return bad("bin counts do not add up to the feature's count");
    set.features.push_back(std::move(d));
  }
  return set;
}

nlohmann::json ClassesToJson(const ClassDistributions& c) {
  return {{"structured", SetToJson(c.structured)}, {"unstructured", SetToJson(c.unstructured)}};
}

Result<ClassDistributions> ClassesFromJson(const nlohmann::json& json, const std::string& where) {
  if (!json.is_object() || !json.contains("structured") || !json.contains("unstructured")) {
    return Status::InvalidArgument("source statistics: " + where + ": expected 'structured' and 'unstructured'");
  }
  Result<DistributionSet> s = SetFromJson(json["structured"], where + ".structured");
  if (!s.ok()) return s.status();
  Result<DistributionSet> u = SetFromJson(json["unstructured"], where + ".unstructured");
  if (!u.ok()) return u.status();
  if (s->names != u->names) return Status::InvalidArgument("source statistics: " + where + ": classes differ in features");
  return ClassDistributions{std::move(*s), std::move(*u)};
}

nlohmann::json ContentJson(const SourceStatistics& stats) {
  nlohmann::json features = nlohmann::json::object();
  for (const auto& [view, classes] : stats.features) features[std::string(ViewName(view))] = ClassesToJson(classes);
  return {{"fine_bins", stats.fine_bins}, {"configurations", ClassesToJson(stats.configurations)},
          {"features", features}};
}

}  // namespace

std::string SourceStatistics::Id() const { return HashHex(Fnv1a(ContentJson(*this).dump())); }

std::string SourceStatistics::ToJson() const {
  nlohmann::json json = ContentJson(*this);
  json["format"] = kFormat;
  json["id"] = Id();
  json["provenance"] = provenance;
  return json.dump();
}

Result<SourceStatistics> SourceStatistics::FromJson(std::string_view text) {
  const nlohmann::json json = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (json.is_discarded() || !json.is_object()) return Status::InvalidArgument("source statistics: not a JSON object");
  if (!json.contains("format") || json["format"] != kFormat) {
    return Status::InvalidArgument("source statistics: field 'format' must be \"" + std::string(kFormat) + "\"");
  }
  SourceStatistics stats;
  if (!json.contains("fine_bins") || !json["fine_bins"].is_number_integer()) {
    return Status::InvalidArgument("source statistics: missing integer 'fine_bins'");
  }
  stats.fine_bins = json["fine_bins"].get<int>();
  if (!json.contains("configurations")) return Status::InvalidArgument("source statistics: missing 'configurations'");
  Result<ClassDistributions> configurations = ClassesFromJson(json["configurations"], "configurations");
  if (!configurations.ok()) return configurations.status();
  stats.configurations = std::move(*configurations);
  if (!json.contains("features") || !json["features"].is_object()) {
    return Status::InvalidArgument("source statistics: missing object 'features'");
  }
  for (const auto& [name, classes] : json["features"].items()) {
    const std::optional<FeatureView> view = ViewFromName(name);
    if (!view) return Status::InvalidArgument("source statistics: unknown view '" + name + "'");
    Result<ClassDistributions> c = ClassesFromJson(classes, "features." + name);
    if (!c.ok()) return c.status();
    if (c->structured.names != ViewFeatureNames(*view)) {
      return Status::InvalidArgument("source statistics: features." + name + " does not list the view's features");
    }
    stats.features.emplace(*view, std::move(*c));
  }
  if (json.contains("provenance")) stats.provenance = json["provenance"];
  if (json.contains("id") && json["id"] != stats.Id()) {
    return Status::InvalidArgument("source statistics: recorded id " + json["id"].dump() +
                                   " does not match the content (" + stats.Id() + "); the file was edited or damaged");
  }
  return stats;
}

Result<SourceStatistics> ComputeSourceStatistics(const LabelledDataset& data, int fine_bins,
                                                 nlohmann::json provenance) {
  if (data.windows.empty()) return Status::InvalidArgument("source statistics: the data set has no windows");
  SourceStatistics stats;
  stats.fine_bins = fine_bins;
  stats.provenance = std::move(provenance);

  FeatureTable configurations{{kParamNames.begin(), kParamNames.end()}, {}};
  std::vector<uint8_t> window_labels;
  for (const WindowRecord& w : data.windows) {
    if (w.configuration < 0 || static_cast<size_t>(w.configuration) >= data.configurations.size()) {
      return Status::InvalidArgument("source statistics: needs a generated data set whose windows know their configuration");
    }
    const SwarmParams& p = data.configurations[static_cast<size_t>(w.configuration)];
    configurations.values.insert(configurations.values.end(), p.values.begin(), p.values.end());
    window_labels.push_back(w.label);
  }
  Result<ClassDistributions> c = SummariseByClass(configurations, window_labels, fine_bins);
  if (!c.ok()) return c.status();
  stats.configurations = std::move(*c);

  std::vector<uint8_t> row_labels;
  row_labels.reserve(static_cast<size_t>(data.rows()));
  for (const WindowRecord& w : data.windows) row_labels.insert(row_labels.end(), static_cast<size_t>(data.rows_per_window()), w.label);
  for (FeatureView view : kViews) {
    const int width = ViewWidth(view);
    FeatureTable rows{ViewFeatureNames(view), std::vector<double>(static_cast<size_t>(data.rows()) * width)};
    for (int64_t r = 0; r < data.rows(); ++r) ProjectRow(view, data.row(r), rows.values.data() + r * width);
    Result<ClassDistributions> v = SummariseByClass(rows, row_labels, fine_bins);
    if (!v.ok()) return v.status();
    stats.features.emplace(view, std::move(*v));
  }
  return stats;
}

}  // namespace comot
