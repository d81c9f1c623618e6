#include "engine/transfer/transfer_library.h"

#include <chrono>
#include <cmath>

#include <nlohmann/json.hpp>

#include "engine/transfer/grounded_configuration.h"

namespace comot {
namespace {

constexpr std::string_view kFormat = "comot.transfer_library.v1";

using Json = nlohmann::json;

Json StatsToJson(const FeatureStatistics& s) {
  return {{"mean", s.mean}, {"mean_abs", s.mean_abs}, {"sd", s.sd}, {"min", s.min}, {"max", s.max}};
}

Json MappingToJson(const TransferMapping& m) {
  Json features = Json::array();
  for (const FeatureMapping& f : m.features) {
    features.push_back({{"target", f.target}, {"source", f.source}, {"kld", f.kld}, {"degenerate", f.degenerate},
                        {"source_stats", StatsToJson(f.source_stats)}, {"target_stats", StatsToJson(f.target_stats)}});
  }
  return {{"mode", ModeName(m.options.mode)}, {"selection", SelectionName(m.options.selection)},
          {"bins", m.options.bins}, {"smoothing", m.options.smoothing}, {"source_names", m.source_names},
          {"target_names", m.target_names}, {"features", features}, {"divergences", m.divergences}};
}

// Reads JSON fields with messages that say which field of which part is wrong.
class Reader {
 public:
  explicit Reader(std::string where) : where_(std::move(where)) {}

  Status Fail(const std::string& what) const {
    return Status::InvalidArgument("transfer library: " + where_ + ": " + what);
  }
  Status Number(const Json& j, const char* key, double* out) const {
    if (!j.contains(key) || !j[key].is_number() || !std::isfinite(j[key].get<double>())) {
      return Fail(std::string("field '") + key + "' must be a finite number");
    }
    *out = j[key].get<double>();
    return Status::Ok();
  }
  Status Integer(const Json& j, const char* key, int64_t* out) const {
    if (!j.contains(key) || !j[key].is_number_integer()) return Fail(std::string("field '") + key + "' must be an integer");
    *out = j[key].get<int64_t>();
    return Status::Ok();
  }
  Status String(const Json& j, const char* key, std::string* out) const {
    if (!j.contains(key) || !j[key].is_string()) return Fail(std::string("field '") + key + "' must be a string");
    *out = j[key].get<std::string>();
    return Status::Ok();
  }
  Status Strings(const Json& j, const char* key, std::vector<std::string>* out) const {
    if (!j.contains(key) || !j[key].is_array()) return Fail(std::string("field '") + key + "' must be an array");
    for (const Json& s : j[key]) {
      if (!s.is_string()) return Fail(std::string("field '") + key + "' must hold strings");
      out->push_back(s.get<std::string>());
    }
    return Status::Ok();
  }

 private:
  std::string where_;
};

Status StatsFromJson(const Reader& r, const Json& j, FeatureStatistics* s) {
  if (!j.is_object()) return r.Fail("statistics must be objects");
  COMOT_RETURN_IF_ERROR(r.Number(j, "mean", &s->mean));
  COMOT_RETURN_IF_ERROR(r.Number(j, "mean_abs", &s->mean_abs));
  COMOT_RETURN_IF_ERROR(r.Number(j, "sd", &s->sd));
  COMOT_RETURN_IF_ERROR(r.Number(j, "min", &s->min));
  return r.Number(j, "max", &s->max);
}

Result<TransferMapping> MappingFromJson(const Json& j, const std::string& where) {
  const Reader r(where);
  if (!j.is_object()) return r.Fail("must be an object");
  TransferMapping m;
  std::string mode, selection;
  COMOT_RETURN_IF_ERROR(r.String(j, "mode", &mode));
  COMOT_RETURN_IF_ERROR(r.String(j, "selection", &selection));
  const std::optional<TransferMode> parsed_mode = ModeFromName(mode);
  const std::optional<SimilarFeature> parsed_selection = SelectionFromName(selection);
  if (!parsed_mode) return r.Fail("unknown mode '" + mode + "' (paper or robust)");
  if (!parsed_selection) return r.Fail("unknown selection '" + selection + "' (same_name, min_kld or max_kld)");
  m.options.mode = *parsed_mode;
  m.options.selection = *parsed_selection;
  int64_t bins = 0;
  COMOT_RETURN_IF_ERROR(r.Integer(j, "bins", &bins));
  m.options.bins = static_cast<int>(bins);
  COMOT_RETURN_IF_ERROR(r.Number(j, "smoothing", &m.options.smoothing));
  COMOT_RETURN_IF_ERROR(r.Strings(j, "source_names", &m.source_names));
  COMOT_RETURN_IF_ERROR(r.Strings(j, "target_names", &m.target_names));
  if (!j.contains("features") || !j["features"].is_array() || j["features"].size() != m.target_names.size()) {
    return r.Fail("'features' must hold one mapping per target feature");
  }
  for (const Json& f : j["features"]) {
    FeatureMapping fm;
    int64_t target = 0, source = 0;
    COMOT_RETURN_IF_ERROR(r.Integer(f, "target", &target));
    COMOT_RETURN_IF_ERROR(r.Integer(f, "source", &source));
    if (target != static_cast<int64_t>(m.features.size()) || source < 0 ||
        source >= static_cast<int64_t>(m.source_names.size())) {
      return r.Fail("feature mapping " + std::to_string(m.features.size()) + " has an out-of-range index");
    }
    fm.target = static_cast<int>(target);
    fm.source = static_cast<int>(source);
    COMOT_RETURN_IF_ERROR(r.Number(f, "kld", &fm.kld));
    if (!f.contains("degenerate") || !f["degenerate"].is_boolean()) return r.Fail("field 'degenerate' must be a boolean");
    fm.degenerate = f["degenerate"].get<bool>();
    if (!f.contains("source_stats") || !f.contains("target_stats")) return r.Fail("a feature mapping lacks its statistics");
    COMOT_RETURN_IF_ERROR(StatsFromJson(r, f["source_stats"], &fm.source_stats));
    COMOT_RETURN_IF_ERROR(StatsFromJson(r, f["target_stats"], &fm.target_stats));
    // A stored version keeps the flags it was built with: one built before IsDegenerate's relative
    // test marked a near-constant feature as varying and still means what it meant. Only a varying
    // mark that would divide by zero is refused.
    const double divisor = m.options.mode == TransferMode::kPaper ? fm.target_stats.mean : fm.target_stats.sd;
    if (!fm.degenerate && !(std::isfinite(divisor) && divisor != 0.0)) {
      return r.Fail("feature mapping " + std::to_string(fm.target) +
                    " is marked as varying but its statistics have nothing to divide by");
    }
    m.features.push_back(fm);
  }
  if (!j.contains("divergences") || !j["divergences"].is_array() || j["divergences"].size() != m.target_names.size()) {
    return r.Fail("'divergences' must hold one row per target feature");
  }
  for (const Json& row : j["divergences"]) {
    if (!row.is_array() || row.size() != m.source_names.size()) return r.Fail("a divergence row has the wrong length");
    std::vector<double> values;
    for (const Json& v : row) {
      if (!v.is_number()) return r.Fail("divergences must be numbers");
      values.push_back(v.get<double>());
    }
    m.divergences.push_back(std::move(values));
  }
  return m;
}

double MeanKld(const TransferMapping& m) {
  double sum = 0.0;
  for (const FeatureMapping& f : m.features) sum += f.kld;
  return m.features.empty() ? 0.0 : sum / static_cast<double>(m.features.size());
}

SwarmParams MapConfiguration(const TransferMapping& m, const SwarmParams& params, const PlatformDescription& into) {
  SwarmParams out;
  for (int p = 0; p < kParamCount; ++p) out.values[p] = m.Apply(p, params.values[p]);
  return Clamp(into, out);
}

// A parameter uniform over its bounds: the statistics the bounds mapping is the robust mapping of.
FeatureStatistics UniformOver(const ParamBounds& b) {
  FeatureStatistics s;
  s.min = b.min;
  s.max = b.max;
  s.mean = 0.5 * (b.min + b.max);
  s.sd = b.span() / std::sqrt(12.0);
  // E|x| of U(min, max): the scale Algorithm 1 would normalise by.
  s.mean_abs = b.min >= 0.0 || b.max <= 0.0 ? std::fabs(s.mean)
                                             : (b.min * b.min + b.max * b.max) / (2.0 * b.span());
  return s;
}

TransferMapping BoundsMapping(const PlatformDescription& from, const PlatformDescription& to) {
  TransferMapping m;
  m.options.mode = TransferMode::kRobust;
  m.options.selection = SimilarFeature::kSameName;
  m.source_names = m.target_names = std::vector<std::string>(kParamNames.begin(), kParamNames.end());
  for (int p = 0; p < kParamCount; ++p) {
    FeatureMapping f{p, p, 0.0, UniformOver(to.bounds[p]), UniformOver(from.bounds[p]), false};
    f.degenerate = IsDegenerate(m.options.mode, f.target_stats);
    m.features.push_back(f);
    m.divergences.push_back(std::vector<double>(kParamCount, 0.0));
  }
  return m;
}

}  // namespace

std::string_view ConfigurationTransferName(ConfigurationTransfer c) {
  switch (c) {
    case ConfigurationTransfer::kBounds: return "bounds";
    case ConfigurationTransfer::kGrounded: return "grounded";
    case ConfigurationTransfer::kAlgorithm1: break;
  }
  return "algorithm1";
}

std::optional<ConfigurationTransfer> ConfigurationTransferFromName(std::string_view name) {
  for (ConfigurationTransfer c :
       {ConfigurationTransfer::kAlgorithm1, ConfigurationTransfer::kBounds, ConfigurationTransfer::kGrounded}) {
    if (ConfigurationTransferName(c) == name) return c;
  }
  return std::nullopt;
}

std::string_view BalanceName(SourceBalance balance) {
  return balance == SourceBalance::kClassBalanced ? "class_balanced" : "robot_share";
}

std::optional<SourceBalance> BalanceFromName(std::string_view name) {
  if (name == "class_balanced") return SourceBalance::kClassBalanced;
  if (name == "robot_share") return SourceBalance::kRobotShare;
  return std::nullopt;
}

SwarmParams TransferLibrary::ConfigToBoids(const SwarmParams& robot, const PlatformDescription& boids) const {
  return MapConfiguration(config_r2b, robot, boids);
}

SwarmParams TransferLibrary::ConfigToRobot(const SwarmParams& boid, const PlatformDescription& robot) const {
  const SwarmParams mapped = MapConfiguration(config_b2r, boid, robot);
  return options.configuration == ConfigurationTransfer::kGrounded ? ProjectFeasible(robot, mapped) : mapped;
}

void TransferLibrary::FeaturesToBoids(double* rows, size_t n) const {
  const size_t width = features_r2b.features.size();
  for (size_t r = 0; r < n; ++r) features_r2b.ApplyRow(rows + r * width);
}

std::string TransferLibrary::ToJson() const {
  const Json json = {
      {"format", kFormat},
      {"platform", platform},
      {"mode", ModeName(options.transfer.mode)},
      {"selection", SelectionName(options.transfer.selection)},
      {"configuration", ConfigurationTransferName(options.configuration)},
      {"view", ViewName(options.view)},
      {"balance", BalanceName(options.balance)},
      {"bins", options.transfer.bins},
      {"smoothing", options.transfer.smoothing},
      {"source_statistics_id", source_statistics_id},
      {"source_structured_share", source_structured_share},
      {"random_behaviours", random_behaviours},
      {"collective_behaviours", collective_behaviours},
      {"behaviour_names", behaviour_names},
      {"config_r2b", MappingToJson(config_r2b)},
      {"config_b2r", MappingToJson(config_b2r)},
      {"features_r2b", MappingToJson(features_r2b)},
      {"features_b2r", MappingToJson(features_b2r)},
      {"metrics",
       {{"build_seconds", metrics.build_seconds},
        {"robot_rows", metrics.robot_rows},
        {"mean_config_kld", metrics.mean_config_kld},
        {"mean_feature_kld", metrics.mean_feature_kld}}}};
  return json.dump(1);
}

Result<TransferLibrary> TransferLibrary::FromJson(std::string_view text) {
  const Json json = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  const Reader r("document");
  if (json.is_discarded() || !json.is_object()) return r.Fail("not a JSON object");
  if (!json.contains("format") || json["format"] != kFormat) {
    return r.Fail("field 'format' must be \"" + std::string(kFormat) + "\"");
  }
  TransferLibrary lib;
  std::string mode, selection, view, balance, configuration;
  COMOT_RETURN_IF_ERROR(r.String(json, "platform", &lib.platform));
  COMOT_RETURN_IF_ERROR(r.String(json, "configuration", &configuration));
  const auto parsed_configuration = ConfigurationTransferFromName(configuration);
  if (!parsed_configuration) return r.Fail("unknown configuration transfer '" + configuration + "' (bounds or algorithm1)");
  lib.options.configuration = *parsed_configuration;
  COMOT_RETURN_IF_ERROR(r.String(json, "mode", &mode));
  COMOT_RETURN_IF_ERROR(r.String(json, "selection", &selection));
  COMOT_RETURN_IF_ERROR(r.String(json, "view", &view));
  COMOT_RETURN_IF_ERROR(r.String(json, "balance", &balance));
  const auto parsed_mode = ModeFromName(mode);
  const auto parsed_selection = SelectionFromName(selection);
  const auto parsed_view = ViewFromName(view);
  const auto parsed_balance = BalanceFromName(balance);
  if (!parsed_mode) return r.Fail("unknown mode '" + mode + "' (paper or robust)");
  if (!parsed_selection) return r.Fail("unknown selection '" + selection + "'");
  if (!parsed_view) return r.Fail("unknown view '" + view + "'");
  if (!parsed_balance) return r.Fail("unknown balance '" + balance + "' (class_balanced or robot_share)");
  lib.options.transfer.mode = *parsed_mode;
  lib.options.transfer.selection = *parsed_selection;
  lib.options.view = *parsed_view;
  lib.options.balance = *parsed_balance;
  int64_t bins = 0, random = 0, collective = 0, rows = 0;
  COMOT_RETURN_IF_ERROR(r.Integer(json, "bins", &bins));
  lib.options.transfer.bins = static_cast<int>(bins);
  COMOT_RETURN_IF_ERROR(r.Number(json, "smoothing", &lib.options.transfer.smoothing));
  COMOT_RETURN_IF_ERROR(r.String(json, "source_statistics_id", &lib.source_statistics_id));
  COMOT_RETURN_IF_ERROR(r.Number(json, "source_structured_share", &lib.source_structured_share));
  COMOT_RETURN_IF_ERROR(r.Integer(json, "random_behaviours", &random));
  COMOT_RETURN_IF_ERROR(r.Integer(json, "collective_behaviours", &collective));
  lib.random_behaviours = static_cast<int>(random);
  lib.collective_behaviours = static_cast<int>(collective);
  COMOT_RETURN_IF_ERROR(r.Strings(json, "behaviour_names", &lib.behaviour_names));
  struct Part {
    const char* key;
    TransferMapping* mapping;
    std::vector<std::string> names;
  };
  const std::vector<std::string> params(kParamNames.begin(), kParamNames.end());
  for (const Part& part : {Part{"config_r2b", &lib.config_r2b, params}, Part{"config_b2r", &lib.config_b2r, params},
                           Part{"features_r2b", &lib.features_r2b, ViewFeatureNames(lib.options.view)},
                           Part{"features_b2r", &lib.features_b2r, ViewFeatureNames(lib.options.view)}}) {
    if (!json.contains(part.key)) return r.Fail(std::string("missing '") + part.key + "'");
    Result<TransferMapping> m = MappingFromJson(json[part.key], part.key);
    if (!m.ok()) return m.status();
    if (m->target_names != part.names || m->source_names != part.names) {
      return Reader(part.key).Fail("its features are not those of the library's view and parameters");
    }
    *part.mapping = std::move(*m);
  }
  if (!json.contains("metrics") || !json["metrics"].is_object()) return r.Fail("missing object 'metrics'");
  const Reader metrics("metrics");
  COMOT_RETURN_IF_ERROR(metrics.Number(json["metrics"], "build_seconds", &lib.metrics.build_seconds));
  COMOT_RETURN_IF_ERROR(metrics.Integer(json["metrics"], "robot_rows", &rows));
  lib.metrics.robot_rows = rows;
  COMOT_RETURN_IF_ERROR(metrics.Number(json["metrics"], "mean_config_kld", &lib.metrics.mean_config_kld));
  COMOT_RETURN_IF_ERROR(metrics.Number(json["metrics"], "mean_feature_kld", &lib.metrics.mean_feature_kld));
  return lib;
}

Result<TransferLibrary> BuildLibrary(const SourceStatistics& source, const RobotDataset& robot,
                                     const PlatformDescription& platform, const LibraryOptions& options,
                                     const PlatformDescription& boids) {
  const auto started = std::chrono::steady_clock::now();
  const auto view_stats = source.features.find(options.view);
  if (view_stats == source.features.end()) {
    return Status::InvalidArgument("transfer library: the source statistics have no '" +
                                   std::string(ViewName(options.view)) + "' view");
  }
  if (robot.behaviours.empty()) return Status::InvalidArgument("transfer library: no robot behaviours to build from");
  for (const RobotBehaviour& b : robot.behaviours) {
    if (b.rows() == 0) return Status::InvalidArgument("transfer library: behaviour '" + b.name + "' has no telemetry");
  }
  std::vector<uint8_t> config_labels, row_labels;
  const FeatureTable configs = ConfigurationTable(robot, &config_labels);
  const FeatureTable rows = FeatureRowTable(robot, options.view, &row_labels);
  Result<DistributionSet> robot_configs = Summarise(configs, source.fine_bins);
  if (!robot_configs.ok()) return robot_configs.status();
  Result<DistributionSet> robot_rows = Summarise(rows, source.fine_bins);
  if (!robot_rows.ok()) return robot_rows.status();

  const auto share = [&](const std::vector<uint8_t>& labels) {
    if (options.balance == SourceBalance::kClassBalanced) return 0.5;
    double collective = 0.0;
    for (uint8_t l : labels) collective += l;
    return collective / static_cast<double>(labels.size());
  };
  const DistributionSet boid_configs = Mix(source.configurations, share(config_labels));
  const DistributionSet boid_rows = Mix(view_stats->second, share(row_labels));

  TransferLibrary lib;
  lib.platform = platform.name;
  lib.options = options;
  lib.source_statistics_id = source.Id();
  lib.source_structured_share = share(row_labels);
  lib.random_behaviours = robot.random_count();
  lib.collective_behaviours = robot.collective_count();
  for (const RobotBehaviour& b : robot.behaviours) lib.behaviour_names.push_back(b.name);
  struct Direction {
    const DistributionSet& from;
    const DistributionSet& to;
    TransferMapping* out;
  };
  std::vector<Direction> directions = {Direction{boid_rows, *robot_rows, &lib.features_r2b},
                                       Direction{*robot_rows, boid_rows, &lib.features_b2r}};
  if (options.configuration == ConfigurationTransfer::kAlgorithm1) {
    directions.push_back({boid_configs, *robot_configs, &lib.config_r2b});
    directions.push_back({*robot_configs, boid_configs, &lib.config_b2r});
  } else if (options.configuration == ConfigurationTransfer::kBounds) {
    lib.config_r2b = BoundsMapping(platform, boids);
    lib.config_b2r = BoundsMapping(boids, platform);
  } else {
    Result<TransferMapping> r2b = GroundedMapping(platform, boids);
    if (!r2b.ok()) return r2b.status();
    Result<TransferMapping> b2r = GroundedMapping(boids, platform);
    if (!b2r.ok()) return b2r.status();
    lib.config_r2b = std::move(*r2b);
    lib.config_b2r = std::move(*b2r);
  }
  for (const Direction& d : directions) {
    Result<TransferMapping> m = BuildMapping(d.from, d.to, options.transfer);
    if (!m.ok()) return m.status();
    *d.out = std::move(*m);
  }
  lib.metrics.robot_rows = static_cast<int64_t>(rows.rows());
  lib.metrics.mean_config_kld = MeanKld(lib.config_r2b);
  lib.metrics.mean_feature_kld = MeanKld(lib.features_r2b);
  lib.metrics.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return lib;
}

}  // namespace comot
