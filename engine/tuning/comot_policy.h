// ComotPolicy: the trained CoMoT actor as an artefact (data/comot_policy.json) — network weights,
// the bounds that normalise its observation, ω, the algorithm and seed it came from, and the hash of
// the knowledge base whose reward it was trained on — ComotTuner, the greedy tuner that uses it, and
// MakeTuner, CoMoT or a baseline by name.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "engine/common/status.h"
#include "engine/platform/platform_description.h"
#include "engine/recognition/knowledge_base.h"
#include "engine/rl/ppo.h"
#include "engine/tuning/tuner.h"

namespace comot {

class ComotPolicy {
 public:
  ComotPolicy() = default;
  ComotPolicy(SquashedGaussianPolicy actor, PlatformDescription platform, double omega_fraction,
              std::string knowledge_base_hash, nlohmann::json provenance);

  // Greedy perturbation in [−1, 1]^11 for a configuration and the last window's f.
  Eigen::VectorXd Act(const SwarmParams& params, double last_structured_fraction) const;

  const PlatformDescription& platform() const { return platform_; }
  double omega_fraction() const { return omega_fraction_; }
  const std::string& knowledge_base_hash() const { return knowledge_base_hash_; }
  const nlohmann::json& provenance() const { return provenance_; }
  const SquashedGaussianPolicy& actor() const { return actor_; }

  std::string ToJson() const;
  // Rejects malformed files, networks of the wrong shape, non-finite weights, bounds other than
  // `platform`'s, and a knowledge-base hash other than `kb`'s (a policy trained on another reward).
  static Result<ComotPolicy> FromJson(std::string_view text, const KnowledgeBase& kb,
                                      const PlatformDescription& platform);

 private:
  SquashedGaussianPolicy actor_;
  PlatformDescription platform_;
  double omega_fraction_ = 0.1;
  std::string knowledge_base_hash_;
  nlohmann::json provenance_ = nlohmann::json::object();
};

// Runs the greedy policy for the whole budget on the running swarm, each step perturbing the last
// configuration; the final configuration is the one chosen.
//
// The policy acts on (configuration, last window's f). A training episode starts with f = 0, nothing
// observed yet; when the start configuration has already been watched — the robots' recent frames,
// judged through a library — `observed_start_fraction` is that window's f and the first step acts on
// it instead.
class ComotTuner : public Tuner {
 public:
  explicit ComotTuner(const ComotPolicy& policy, std::optional<double> observed_start_fraction = std::nullopt)
      : policy_(policy), observed_start_fraction_(observed_start_fraction) {}
  std::string name() const override { return "comot"; }
  TuneResult Tune(const SwarmParams& start, const PlatformDescription& platform, int budget,
                  const ConfigurationEvaluator& evaluate) override;

 private:
  const ComotPolicy& policy_;
  std::optional<double> observed_start_fraction_;
};

// The tuners a caller may choose by name, indexed by TunerKind.
enum class TunerKind { kComot, kRandomSearch, kHillClimb };
inline constexpr std::array<std::string_view, 3> kTunerNames = {"comot", "random_search", "hill_climb"};

// INVALID_ARGUMENT listing kTunerNames for any other name.
Result<TunerKind> ParseTunerName(std::string_view name);

// The tuner of `kind`: CoMoT over `policy`, starting from `observed_start_fraction` when given, or a
// baseline seeded by `seed`. The baselines do not condition on an observation — they only compare the
// rewards of their own windows — so they ignore `observed_start_fraction`; CoMoT ignores `seed`, its
// greedy policy being deterministic.
std::unique_ptr<Tuner> MakeTuner(TunerKind kind, const ComotPolicy& policy, uint64_t seed,
                                 std::optional<double> observed_start_fraction = std::nullopt);

}  // namespace comot
