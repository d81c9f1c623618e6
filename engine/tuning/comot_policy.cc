#include "engine/tuning/comot_policy.h"

#include <cmath>

#include "engine/tuning/tuning_environment.h"

namespace comot {
namespace {

constexpr std::string_view kFormat = "comot.policy.v1";

nlohmann::json BoundsToJson(const PlatformDescription& platform) {
  nlohmann::json bounds = nlohmann::json::object();
  for (int i = 0; i < kParamCount; ++i) {
    bounds[std::string(kParamNames[i])] = {platform.bounds[i].min, platform.bounds[i].max};
  }
  return bounds;
}

Status Invalid(const std::string& message) { return Status::InvalidArgument("policy: " + message); }

}  // namespace

ComotPolicy::ComotPolicy(SquashedGaussianPolicy actor, PlatformDescription platform, double omega_fraction,
                         std::string knowledge_base_hash, nlohmann::json provenance)
    : actor_(std::move(actor)),
      platform_(std::move(platform)),
      omega_fraction_(omega_fraction),
      knowledge_base_hash_(std::move(knowledge_base_hash)),
      provenance_(std::move(provenance)) {}

Eigen::VectorXd ComotPolicy::Act(const SwarmParams& params, double last_structured_fraction) const {
  return actor_.Greedy(TuningObservation(platform_, params, last_structured_fraction));
}

std::string ComotPolicy::ToJson() const {
  const Mlp& mean = actor_.mean();
  const Eigen::MatrixXd& log_std = actor_.log_std();
  nlohmann::json json = {
      {"format", kFormat},
      {"platform", platform_.name},
      {"bounds", BoundsToJson(platform_)},
      {"omega_fraction", omega_fraction_},
      {"knowledge_base_hash", knowledge_base_hash_},
      {"observation", "11 parameters mapped to [-1, 1] by the bounds, then 2f - 1 of the last window"},
      {"action", "tanh(mean) in [-1, 1]^11, times omega = omega_fraction x each range"},
      {"layer_sizes", mean.layer_sizes()},
      {"weights", mean.Flatten()},
      {"log_std", std::vector<double>(log_std.data(), log_std.data() + log_std.size())},
      {"provenance", provenance_}};
  return json.dump(1);
}

Result<ComotPolicy> ComotPolicy::FromJson(std::string_view text, const KnowledgeBase& kb,
                                          const PlatformDescription& platform) {
  const nlohmann::json json = nlohmann::json::parse(text, nullptr, false);
  if (json.is_discarded() || !json.is_object()) return Invalid("not a JSON object");
  if (!json.contains("format") || json["format"] != kFormat) return Invalid("field 'format' must be \"" + std::string(kFormat) + "\"");
  for (const char* field : {"layer_sizes", "weights", "log_std", "bounds", "omega_fraction", "knowledge_base_hash"}) {
    if (!json.contains(field)) return Invalid(std::string("missing field '") + field + "'");
  }
  std::vector<int> sizes;
  std::vector<double> weights, log_std;
  try {
    sizes = json["layer_sizes"].get<std::vector<int>>();
    weights = json["weights"].get<std::vector<double>>();
    log_std = json["log_std"].get<std::vector<double>>();
  } catch (const nlohmann::json::exception&) {
    return Invalid("layer_sizes, weights and log_std must be arrays of numbers");
  }
  if (sizes.size() < 2 || sizes.front() != kTuningObservationSize || sizes.back() != kParamCount) {
    return Invalid("network must map " + std::to_string(kTuningObservationSize) + " observations to " +
                   std::to_string(kParamCount) + " actions, file has layer sizes " + json["layer_sizes"].dump());
  }
  for (int size : sizes) {
    if (size <= 0 || size > 4096) return Invalid("layer sizes must be in [1, 4096]");
  }
  if (log_std.size() != static_cast<size_t>(kParamCount)) return Invalid("log_std must have 11 entries");
  if (json["bounds"] != BoundsToJson(platform)) {
    return Invalid("trained on other parameter bounds than platform '" + platform.name + "'");
  }
  const std::string hash = json["knowledge_base_hash"].is_string() ? json["knowledge_base_hash"].get<std::string>() : "";
  if (hash != kb.HashHex()) {
    return Invalid("trained on knowledge base " + hash + ", but the knowledge base in use is " + kb.HashHex() +
                   " (retrain the policy with `comotctl policy train`)");
  }
  const double omega = json["omega_fraction"].is_number() ? json["omega_fraction"].get<double>() : -1.0;
  if (!(omega > 0.0 && omega <= 1.0)) return Invalid("omega_fraction must be in (0, 1]");

  Rng unused(0);
  SquashedGaussianPolicy actor(sizes.front(), sizes.back(),
                               std::vector<int>(sizes.begin() + 1, sizes.end() - 1), 0.0, unused);
  const Status loaded = actor.mean().Unflatten(weights);
  if (!loaded.ok()) return Invalid(loaded.message());
  for (int i = 0; i < kParamCount; ++i) {
    if (!std::isfinite(log_std[static_cast<size_t>(i)])) return Invalid("log_std must be finite");
    actor.log_std()(i, 0) = log_std[static_cast<size_t>(i)];
  }
  return ComotPolicy(std::move(actor), platform, omega, hash, json.value("provenance", nlohmann::json::object()));
}

TuneResult ComotTuner::Tune(const SwarmParams& start, const PlatformDescription& platform, int budget,
                            const ConfigurationEvaluator& evaluate) {
  TuneResult result{start, {}};
  const SwarmParams omega = ActionScale(platform, policy_.omega_fraction());
  double last_fraction = observed_start_fraction_.value_or(0.0);
  for (int step = 0; step < budget; ++step) {
    result.chosen = ApplyPerturbation(platform, result.chosen, policy_.Act(result.chosen, last_fraction), omega);
    last_fraction = evaluate(result.chosen);
    result.trace.push_back({result.chosen, last_fraction, Reward(last_fraction)});
  }
  return result;
}

Result<TunerKind> ParseTunerName(std::string_view name) {
  std::string allowed;
  for (size_t i = 0; i < kTunerNames.size(); ++i) {
    if (name == kTunerNames[i]) return static_cast<TunerKind>(i);
    allowed += (i == 0 ? "" : ", ") + std::string(kTunerNames[i]);
  }
  return Status::InvalidArgument("'" + std::string(name) + "' is not one of " + allowed);
}

std::unique_ptr<Tuner> MakeTuner(TunerKind kind, const ComotPolicy& policy, uint64_t seed,
                                 std::optional<double> observed_start_fraction) {
  switch (kind) {
    case TunerKind::kComot:
      return std::make_unique<ComotTuner>(policy, observed_start_fraction);
    case TunerKind::kRandomSearch:
      return std::make_unique<RandomSearchTuner>(seed);
    case TunerKind::kHillClimb:
      return std::make_unique<HillClimbTuner>(seed);
  }
  return nullptr;  // unreachable: the switch names every kind
}

}  // namespace comot
