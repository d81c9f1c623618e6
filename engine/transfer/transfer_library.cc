#include "engine/transfer/transfer_library.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <tuple>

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

double MeanKld(const TransferMapping& m) {
  double sum = 0.0;
  for (const FeatureMapping& f : m.features) sum += f.kld;
  return m.features.empty() ? 0.0 : sum / static_cast<double>(m.features.size());
}

// What an honest document can hold, beyond what Algorithm 1's options allow (ValidateBins,
// ValidateSmoothing). Robot rows reach the knowledge base as float32 and the boid statistics come
// from bounded simulations, so no honest statistic lies beyond float32's range; a larger one (mean
// 1e308) can only be forged, and overflows the mappings' arithmetic.
constexpr double kMaxMagnitude = std::numeric_limits<float>::max();
// A KLD between smoothed histograms is ≥ 0 up to the rounding of their probabilities' sums, at most
// kMaxBins · ε ≈ 1e-12: an honest one may sit that little below zero, no further.
constexpr double kKldRounding = 1e-12;

std::string Format(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

// A place in the document by its JSON path ("features_r2b.features[3].source_stats.mean"), and the
// readers of the values there, whose messages name the path: "<path> must be …, got …".
class Path {
 public:
  Path() = default;

  Path operator/(std::string_view key) const {
    return Path(text_.empty() ? std::string(key) : text_ + "." + std::string(key));
  }
  Path operator[](size_t index) const { return Path(text_ + "[" + std::to_string(index) + "]"); }

  Status Fail(const std::string& what) const {
    return Status::InvalidArgument((text_.empty() ? std::string("the document") : text_) + " " + what);
  }
  const std::string& text() const { return text_; }

 private:
  explicit Path(std::string text) : text_(std::move(text)) {}
  std::string text_;
};

// `key` of the object at `at`; `out` points at it.
Status Member(const Json& object, const Path& at, std::string_view key, const Json** out) {
  const auto it = object.find(key);
  if (it == object.end()) return (at / key).Fail("is missing");
  *out = &*it;
  return Status::Ok();
}

// Lower limits of numbers: any, never negative, or a KLD.
constexpr double kAnyNumber = -kMaxMagnitude;
constexpr double kNotNegative = 0.0;
constexpr double kKld = -kKldRounding;

// A finite number within ±kMaxMagnitude, and no less than `least`.
Status NumberValue(const Json& value, const Path& at, double least, double* out) {
  if (!value.is_number()) return at.Fail("must be a number, got " + std::string(value.type_name()));
  *out = value.get<double>();
  if (!std::isfinite(*out) || std::fabs(*out) > kMaxMagnitude) {
    return at.Fail("must be a finite number within ±" + Format(kMaxMagnitude) + ", got " + Format(*out));
  }
  if (*out < least) return at.Fail("must not be below " + Format(least) + ", got " + Format(*out));
  return Status::Ok();
}

Status Number(const Json& object, const Path& at, std::string_view key, double least, double* out) {
  const Json* value = nullptr;
  COMOT_RETURN_IF_ERROR(Member(object, at, key, &value));
  return NumberValue(*value, at / key, least, out);
}

Status Integer(const Json& object, const Path& at, std::string_view key, std::int64_t least, std::int64_t most,
               std::int64_t* out) {
  const Json* value = nullptr;
  COMOT_RETURN_IF_ERROR(Member(object, at, key, &value));
  constexpr auto kLargest = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  const bool fits =
      value->is_number_integer() && !(value->is_number_unsigned() && value->get<std::uint64_t>() > kLargest);
  if (!fits) return (at / key).Fail("must be an integer, got " + std::string(value->type_name()));
  *out = value->get<std::int64_t>();
  if (*out < least || *out > most) {
    return (at / key).Fail("must be within [" + std::to_string(least) + ", " + std::to_string(most) + "], got " +
                           std::to_string(*out));
  }
  return Status::Ok();
}

Status Boolean(const Json& object, const Path& at, std::string_view key, bool* out) {
  const Json* value = nullptr;
  COMOT_RETURN_IF_ERROR(Member(object, at, key, &value));
  if (!value->is_boolean()) return (at / key).Fail("must be true or false, got " + std::string(value->type_name()));
  *out = value->get<bool>();
  return Status::Ok();
}

Status String(const Json& object, const Path& at, std::string_view key, std::string* out) {
  const Json* value = nullptr;
  COMOT_RETURN_IF_ERROR(Member(object, at, key, &value));
  if (!value->is_string()) return (at / key).Fail("must be a string");
  *out = value->get<std::string>();
  return Status::Ok();
}

Status Strings(const Json& object, const Path& at, std::string_view key, std::vector<std::string>* out) {
  const Json* value = nullptr;
  COMOT_RETURN_IF_ERROR(Member(object, at, key, &value));
  if (!value->is_array()) return (at / key).Fail("must be an array of strings");
  for (size_t i = 0; i < value->size(); ++i) {
    if (!(*value)[i].is_string()) return (at / key)[i].Fail("must be a string");
    out->push_back((*value)[i].get<std::string>());
  }
  return Status::Ok();
}

// One of the names `from_name` knows ("mode 'quadratic' is not one of paper, robust").
template <typename T>
Status Choice(const Json& object, const Path& at, std::string_view key, std::optional<T> (*from_name)(std::string_view),
              std::string_view choices, T* out) {
  std::string name;
  COMOT_RETURN_IF_ERROR(String(object, at, key, &name));
  const std::optional<T> value = from_name(name);
  if (!value) return (at / key).Fail("'" + name + "' is not one of " + std::string(choices));
  *out = *value;
  return Status::Ok();
}

Status TransferOptionsFromJson(const Json& object, const Path& at, TransferOptions* options) {
  COMOT_RETURN_IF_ERROR(Choice(object, at, "mode", &ModeFromName, "paper, robust", &options->mode));
  COMOT_RETURN_IF_ERROR(Choice(object, at, "selection", &SelectionFromName, "same_name, min_kld, max_kld",
                               &options->selection));
  std::int64_t bins = 0;
  COMOT_RETURN_IF_ERROR(Integer(object, at, "bins", std::numeric_limits<std::int64_t>::min(),
                                std::numeric_limits<std::int64_t>::max(), &bins));
  COMOT_RETURN_IF_ERROR(ValidateBins(bins, (at / "bins").text()));
  options->bins = static_cast<int>(bins);
  COMOT_RETURN_IF_ERROR(Number(object, at, "smoothing", kAnyNumber, &options->smoothing));
  return ValidateSmoothing(options->smoothing, (at / "smoothing").text());
}

// Statistics as Summarise and Mix compute them, or as the bounds and grounded mappings set them:
// spreads and mean absolute values are never negative and min ≤ max (the robust mapping clamps to
// [min, max]). Their means may lie outside [min, max]: the grounded mapping encodes a scaling with
// mean 0 and the platform's bounds as range.
Status StatsFromJson(const Json& object, const Path& at, FeatureStatistics* s) {
  if (!object.is_object()) return at.Fail("must be an object");
  COMOT_RETURN_IF_ERROR(Number(object, at, "mean", kAnyNumber, &s->mean));
  COMOT_RETURN_IF_ERROR(Number(object, at, "mean_abs", kNotNegative, &s->mean_abs));
  COMOT_RETURN_IF_ERROR(Number(object, at, "sd", kNotNegative, &s->sd));
  COMOT_RETURN_IF_ERROR(Number(object, at, "min", kAnyNumber, &s->min));
  COMOT_RETURN_IF_ERROR(Number(object, at, "max", kAnyNumber, &s->max));
  if (s->min > s->max) return (at / "min").Fail(Format(s->min) + " exceeds max " + Format(s->max));
  return Status::Ok();
}

Status FeatureFromJson(const Json& object, const Path& at, const TransferMapping& m, FeatureMapping* f) {
  if (!object.is_object()) return at.Fail("must be an object");
  const std::int64_t last = static_cast<std::int64_t>(m.target_names.size()) - 1;
  const std::int64_t expected = static_cast<std::int64_t>(m.features.size());
  std::int64_t target = 0, source = 0;
  COMOT_RETURN_IF_ERROR(Integer(object, at, "target", expected, expected, &target));
  COMOT_RETURN_IF_ERROR(Integer(object, at, "source", 0, last, &source));
  if (m.options.selection == SimilarFeature::kSameName && source != target) {
    return (at / "source").Fail("must be " + std::to_string(target) + " (same_name maps a feature onto itself), got " +
                                std::to_string(source));
  }
  f->target = static_cast<int>(target);
  f->source = static_cast<int>(source);
  COMOT_RETURN_IF_ERROR(Number(object, at, "kld", kKld, &f->kld));
  COMOT_RETURN_IF_ERROR(Boolean(object, at, "degenerate", &f->degenerate));
  const Json* stats = nullptr;
  COMOT_RETURN_IF_ERROR(Member(object, at, "source_stats", &stats));
  COMOT_RETURN_IF_ERROR(StatsFromJson(*stats, at / "source_stats", &f->source_stats));
  COMOT_RETURN_IF_ERROR(Member(object, at, "target_stats", &stats));
  COMOT_RETURN_IF_ERROR(StatsFromJson(*stats, at / "target_stats", &f->target_stats));
  // A stored version keeps the flags it was built with: one built before IsDegenerate's relative
  // test marked a near-constant feature as varying and still means what it meant. Only a varying
  // mark that would divide by zero is refused.
  const double divisor = m.options.mode == TransferMode::kPaper ? f->target_stats.mean : f->target_stats.sd;
  if (!f->degenerate && divisor == 0.0) {
    return (at / "degenerate").Fail("is false but the target statistics have nothing to divide by");
  }
  return Status::Ok();
}

// Algorithm 1 copies each feature's KLD from its divergence row, at the column it selects.
Status CheckSelection(const TransferMapping& m, const Path& at) {
  for (const FeatureMapping& f : m.features) {
    const std::vector<double>& row = m.divergences[static_cast<size_t>(f.target)];
    const Path feature = (at / "features")[static_cast<size_t>(f.target)];
    if (f.kld != row[static_cast<size_t>(f.source)]) {
      return (feature / "kld").Fail("is " + Format(f.kld) + " but divergences[" + std::to_string(f.target) + "][" +
                                    std::to_string(f.source) + "] is " + Format(row[static_cast<size_t>(f.source)]));
    }
    const double chosen = m.options.selection == SimilarFeature::kMinKld   ? *std::min_element(row.begin(), row.end())
                          : m.options.selection == SimilarFeature::kMaxKld ? *std::max_element(row.begin(), row.end())
                                                                           : f.kld;
    if (f.kld != chosen) {
      const std::string extreme = m.options.selection == SimilarFeature::kMinKld ? "smallest" : "largest";
      return (feature / "source").Fail("does not have the " + extreme + " divergence of its row (" +
                                       std::string(SelectionName(m.options.selection)) + " selection)");
    }
  }
  return Status::Ok();
}

// One direction of the library over the features `names` (the 11 parameters, or the view's).
Result<TransferMapping> MappingFromJson(const Json& object, const Path& at, const std::vector<std::string>& names) {
  if (!object.is_object()) return at.Fail("must be an object");
  TransferMapping m;
  COMOT_RETURN_IF_ERROR(TransferOptionsFromJson(object, at, &m.options));
  COMOT_RETURN_IF_ERROR(Strings(object, at, "source_names", &m.source_names));
  COMOT_RETURN_IF_ERROR(Strings(object, at, "target_names", &m.target_names));
  if (m.source_names != names || m.target_names != names) {
    return at.Fail("maps other features than those of the library's view and parameters");
  }
  const Json* features = nullptr;
  COMOT_RETURN_IF_ERROR(Member(object, at, "features", &features));
  if (!features->is_array() || features->size() != names.size()) {
    return (at / "features").Fail("must hold one mapping per feature (" + std::to_string(names.size()) + ")");
  }
  for (size_t i = 0; i < names.size(); ++i) {
    FeatureMapping f;
    COMOT_RETURN_IF_ERROR(FeatureFromJson((*features)[i], (at / "features")[i], m, &f));
    m.features.push_back(f);
  }
  const Json* divergences = nullptr;
  COMOT_RETURN_IF_ERROR(Member(object, at, "divergences", &divergences));
  if (!divergences->is_array() || divergences->size() != names.size()) {
    return (at / "divergences").Fail("must hold one row per feature (" + std::to_string(names.size()) + ")");
  }
  for (size_t k = 0; k < names.size(); ++k) {
    const Json& row = (*divergences)[k];
    const Path row_at = (at / "divergences")[k];
    if (!row.is_array() || row.size() != names.size()) {
      return row_at.Fail("must hold one KLD per feature (" + std::to_string(names.size()) + ")");
    }
    std::vector<double> values(names.size());
    for (size_t j = 0; j < names.size(); ++j) {
      COMOT_RETURN_IF_ERROR(NumberValue(row[j], row_at[j], kKld, &values[j]));
    }
    m.divergences.push_back(std::move(values));
  }
  COMOT_RETURN_IF_ERROR(CheckSelection(m, at));
  return m;
}

// A part's options are those it was built with: `want`, as `reason` says.
Status CheckOptions(const TransferOptions& have, const TransferOptions& want, const Path& at,
                    const std::string& reason) {
  const auto differs = [&](std::string_view key, const std::string& got, const std::string& expected) {
    return (at / key).Fail("must be " + expected + " as " + reason + ", got " + got);
  };
  const auto quoted = [](std::string_view name) { return "'" + std::string(name) + "'"; };
  if (have.mode != want.mode) return differs("mode", quoted(ModeName(have.mode)), quoted(ModeName(want.mode)));
  if (have.selection != want.selection) {
    return differs("selection", quoted(SelectionName(have.selection)), quoted(SelectionName(want.selection)));
  }
  if (have.bins != want.bins) return differs("bins", std::to_string(have.bins), std::to_string(want.bins));
  if (have.smoothing != want.smoothing) return differs("smoothing", Format(have.smoothing), Format(want.smoothing));
  return Status::Ok();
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
  const Path root;
  if (json.is_discarded() || !json.is_object()) return root.Fail("is not a JSON object");
  std::string format;
  COMOT_RETURN_IF_ERROR(String(json, root, "format", &format));
  if (format != kFormat) return (root / "format").Fail("must be \"" + std::string(kFormat) + "\"");
  TransferLibrary lib;
  LibraryOptions& options = lib.options;
  COMOT_RETURN_IF_ERROR(String(json, root, "platform", &lib.platform));
  COMOT_RETURN_IF_ERROR(ValidatePlatformName("platform", lib.platform));
  COMOT_RETURN_IF_ERROR(Choice(json, root, "configuration", &ConfigurationTransferFromName,
                               "grounded, algorithm1, bounds", &options.configuration));
  COMOT_RETURN_IF_ERROR(Choice(json, root, "view", &ViewFromName, "recognition, recognition7, raw12", &options.view));
  COMOT_RETURN_IF_ERROR(
      Choice(json, root, "balance", &BalanceFromName, "class_balanced, robot_share", &options.balance));
  COMOT_RETURN_IF_ERROR(TransferOptionsFromJson(json, root, &options.transfer));
  COMOT_RETURN_IF_ERROR(String(json, root, "source_statistics_id", &lib.source_statistics_id));
  COMOT_RETURN_IF_ERROR(Number(json, root, "source_structured_share", kNotNegative, &lib.source_structured_share));
  if (lib.source_structured_share > 1.0) {
    return (root / "source_structured_share").Fail("must be within [0, 1], got " + Format(lib.source_structured_share));
  }
  if (options.balance == SourceBalance::kClassBalanced && lib.source_structured_share != 0.5) {
    return (root / "source_structured_share")
        .Fail("must be 0.5 for a class_balanced library, got " + Format(lib.source_structured_share));
  }
  std::int64_t random = 0, collective = 0;
  COMOT_RETURN_IF_ERROR(Integer(json, root, "random_behaviours", 0, std::numeric_limits<int>::max(), &random));
  COMOT_RETURN_IF_ERROR(Integer(json, root, "collective_behaviours", 0, std::numeric_limits<int>::max(), &collective));
  lib.random_behaviours = static_cast<int>(random);
  lib.collective_behaviours = static_cast<int>(collective);
  COMOT_RETURN_IF_ERROR(Strings(json, root, "behaviour_names", &lib.behaviour_names));
  // A library is built from at least one behaviour, each random or collective, and names them all.
  if (lib.behaviour_names.empty() || static_cast<std::int64_t>(lib.behaviour_names.size()) != random + collective) {
    return (root / "behaviour_names")
        .Fail("must name the random_behaviours + collective_behaviours (" + std::to_string(random + collective) +
              ", at least 1) it was built from, got " + std::to_string(lib.behaviour_names.size()));
  }
  // The temporal features are mapped with the library's options, and so are the parameters under
  // algorithm1; the bounds and grounded parameter mappings are robust same_name scalings with
  // Algorithm 1's default options.
  const bool parameters_follow = options.configuration == ConfigurationTransfer::kAlgorithm1;
  const std::string scaling = "every " + std::string(ConfigurationTransferName(options.configuration)) +
                              " configuration mapping has";
  struct Part {
    const char* key;
    TransferMapping* mapping;
    std::vector<std::string> names;
    TransferOptions options;
    std::string reason;
  };
  const std::vector<std::string> params(kParamNames.begin(), kParamNames.end());
  const std::vector<std::string> features = ViewFeatureNames(options.view);
  const std::string library_options = "the library's options say";
  for (const Part& part :
       {Part{"config_r2b", &lib.config_r2b, params, parameters_follow ? options.transfer : TransferOptions{},
             parameters_follow ? library_options : scaling},
        Part{"config_b2r", &lib.config_b2r, params, parameters_follow ? options.transfer : TransferOptions{},
             parameters_follow ? library_options : scaling},
        Part{"features_r2b", &lib.features_r2b, features, options.transfer, library_options},
        Part{"features_b2r", &lib.features_b2r, features, options.transfer, library_options}}) {
    const Json* value = nullptr;
    COMOT_RETURN_IF_ERROR(Member(json, root, part.key, &value));
    Result<TransferMapping> m = MappingFromJson(*value, root / part.key, part.names);
    if (!m.ok()) return m.status();
    COMOT_RETURN_IF_ERROR(CheckOptions(m->options, part.options, root / part.key, part.reason));
    *part.mapping = std::move(*m);
  }
  const Json* metrics = nullptr;
  COMOT_RETURN_IF_ERROR(Member(json, root, "metrics", &metrics));
  const Path at = root / "metrics";
  if (!metrics->is_object()) return at.Fail("must be an object");
  COMOT_RETURN_IF_ERROR(Number(*metrics, at, "build_seconds", kNotNegative, &lib.metrics.build_seconds));
  std::int64_t rows = 0;
  COMOT_RETURN_IF_ERROR(Integer(*metrics, at, "robot_rows", 1, std::numeric_limits<std::int64_t>::max(), &rows));
  lib.metrics.robot_rows = rows;
  for (const auto& [key, mapping, mean] :
       {std::tuple{"mean_config_kld", &lib.config_r2b, &lib.metrics.mean_config_kld},
        std::tuple{"mean_feature_kld", &lib.features_r2b, &lib.metrics.mean_feature_kld}}) {
    COMOT_RETURN_IF_ERROR(Number(*metrics, at, key, kKld, mean));
    if (*mean != MeanKld(*mapping)) {
      return (at / key).Fail("is " + Format(*mean) + " but the R2B mapping's KLDs average " +
                             Format(MeanKld(*mapping)));
    }
  }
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
