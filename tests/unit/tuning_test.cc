#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "data/bundled_data.h"
#include "engine/platform/param_sampling.h"
#include "engine/recognition/window_scoring.h"
#include "engine/tuning/comot_policy.h"
#include "engine/tuning/tuner_evaluation.h"
#include "engine/tuning/tuning_environment.h"

namespace comot {
namespace {

using ::testing::HasSubstr;

const KnowledgeBase& BundledKnowledgeBase() {
  static const KnowledgeBase kb = std::move(KnowledgeBase::FromJson(embedded::KnowledgeBaseJson())).value();
  return kb;
}

const ComotPolicy& BundledPolicy() {
  static const ComotPolicy policy =
      std::move(ComotPolicy::FromJson(embedded::PolicyJson(), BundledKnowledgeBase(), BoidPlatform())).value();
  return policy;
}

double EpisodeReward(BoidSimulator& sim, const SwarmParams& params) {
  sim.SetParams(params);
  Rater rater{RaterConfig{}};
  double total = 0;
  for (const WindowScore& w : ScoreWindows(sim, BundledKnowledgeBase(), rater, 100, 10)) total += w.reward;
  return total;
}

TEST(TuningEnvironment, ObservesBoundsNormalisedParametersAndTheLastFraction) {
  const PlatformDescription boids = BoidPlatform();
  SwarmParams p;
  for (int i = 0; i < kParamCount; ++i) p.values[i] = boids.bounds[i].min;
  p[Param::kRa] = boids.bound(Param::kRa).max;
  const Eigen::VectorXd obs = TuningObservation(boids, p, 0.75);
  ASSERT_EQ(obs.size(), kTuningObservationSize);
  EXPECT_DOUBLE_EQ(obs(static_cast<int>(Param::kWs)), -1.0);
  EXPECT_DOUBLE_EQ(obs(static_cast<int>(Param::kRa)), 1.0);
  EXPECT_DOUBLE_EQ(obs(kParamCount), 0.5);
}

TEST(TuningEnvironment, PerturbationsAreScaledByOmegaAndClamped) {
  const PlatformDescription boids = BoidPlatform();
  const SwarmParams omega = ActionScale(boids);
  SwarmParams p = Clamp(boids, SwarmParams{{0.5, 0.5, 0.1, 3, 1, 50, 250, 250, 0.5, 0.5, 0.5}});
  Eigen::VectorXd action = Eigen::VectorXd::Zero(kParamCount);
  action(static_cast<int>(Param::kWa)) = 1.0;
  action(static_cast<int>(Param::kRc)) = -0.5;
  action(static_cast<int>(Param::kVmax)) = -7.0;  // beyond ±1: treated as -1
  const SwarmParams next = ApplyPerturbation(boids, p, action, omega);
  EXPECT_DOUBLE_EQ(next[Param::kWa], 0.6);
  EXPECT_DOUBLE_EQ(next[Param::kRc], 250 - 0.5 * 48);
  EXPECT_DOUBLE_EQ(next[Param::kVmax], 3 - 0.55);
  // Pushing past a bound stops at it, and Vmin follows Vmax down.
  for (int step = 0; step < 20; ++step) {
    action.setZero();
    action(static_cast<int>(Param::kVmax)) = -1.0;
    p = ApplyPerturbation(boids, p, action, omega);
  }
  EXPECT_DOUBLE_EQ(p[Param::kVmax], 0.5);
  EXPECT_LE(p[Param::kVmin], p[Param::kVmax]);
}

TEST(TuningEnvironment, EpisodesLastOneHundredStepsWithTheWindowReward) {
  TuningEnvironment env(BundledKnowledgeBase(), {});
  env.Reset(3);
  Transition t;
  int steps = 0;
  do {
    t = env.Step(Eigen::VectorXd::Zero(kParamCount));
    ++steps;
    ASSERT_DOUBLE_EQ(t.reward, Reward(env.last_structured_fraction()));
    ASSERT_GE(t.reward, -5.0);
    ASSERT_LE(t.reward, 5.0);
  } while (!t.done);
  EXPECT_EQ(steps, 100);
}

TEST(ComotPolicy, ShippedPolicyMatchesTheShippedKnowledgeBase) {
  EXPECT_EQ(BundledPolicy().knowledge_base_hash(), BundledKnowledgeBase().HashHex());
  EXPECT_EQ(BundledPolicy().provenance()["algorithm"], "ppo");
  const Result<ComotPolicy> again =
      ComotPolicy::FromJson(BundledPolicy().ToJson(), BundledKnowledgeBase(), BoidPlatform());
  ASSERT_TRUE(again.ok()) << again.status().message();
  const SwarmParams mid = Denormalise(BoidPlatform(), SwarmParams{{.5, .5, .5, .5, .5, .5, .5, .5, .5, .5, .5}});
  EXPECT_EQ(again->Act(mid, 0.3), BundledPolicy().Act(mid, 0.3));
}

TEST(ComotPolicy, RejectsCorruptAndMismatchedFiles) {
  const KnowledgeBase& kb = BundledKnowledgeBase();
  const PlatformDescription boids = BoidPlatform();
  nlohmann::json good = nlohmann::json::parse(BundledPolicy().ToJson());
  auto message = [&](const nlohmann::json& j) { return ComotPolicy::FromJson(j.dump(), kb, boids).status().message(); };

  EXPECT_THAT(ComotPolicy::FromJson("{\"format\": ", kb, boids).status().message(), HasSubstr("not a JSON object"));
  nlohmann::json j = good;
  j["knowledge_base_hash"] = "0123456789abcdef";
  EXPECT_THAT(message(j), HasSubstr("trained on knowledge base 0123456789abcdef"));
  j = good;
  j["layer_sizes"][0] = 7;
  EXPECT_THAT(message(j), HasSubstr("network must map 12 observations to 11 actions"));
  j = good;
  j["weights"].erase(j["weights"].size() - 1);
  EXPECT_THAT(message(j), HasSubstr("network expects"));
  j = good;
  j["weights"][5] = "x";
  EXPECT_THAT(message(j), HasSubstr("arrays of numbers"));
  j = good;
  j["bounds"]["Ra"][1] = 900;
  EXPECT_THAT(message(j), HasSubstr("other parameter bounds"));
  j = good;
  j.erase("log_std");
  EXPECT_THAT(message(j), HasSubstr("missing field 'log_std'"));
}

TEST(ComotTuner, TunedRandomStartSwarmsWhereTheUntunedStartDoesNot) {
  const PlatformDescription boids = BoidPlatform();
  int checked = 0;
  for (uint64_t seed = 1; seed < 40 && checked < 3; ++seed) {
    Rng rng(seed);
    const SwarmParams start = SampleUniform(boids, rng);
    BoidSimulator untuned({}, start, seed);
    if (EpisodeReward(untuned, start) >= 250) continue;  // only starts that do not swarm on their own
    BoidSimulator sim({}, start, seed);
    BoidWindowEvaluator evaluate(sim, BundledKnowledgeBase());
    ComotTuner tuner(BundledPolicy());
    const TuneResult result = tuner.Tune(start, boids, 10, std::ref(evaluate));
    ASSERT_EQ(result.trace.size(), 10u);
    EXPECT_TRUE(Validate(boids, result.chosen).ok());
    EXPECT_GE(EpisodeReward(sim, result.chosen), 250.0) << "start seed " << seed;
    ++checked;
  }
  EXPECT_EQ(checked, 3);
}

TEST(ComotTuner, AnObservedStartFractionIsTheFirstObservation) {
  const PlatformDescription boids = BoidPlatform();
  const ComotPolicy& policy = BundledPolicy();
  const SwarmParams omega = ActionScale(boids, policy.omega_fraction());
  Rng rng(11);
  const SwarmParams start = SampleUniform(boids, rng);
  // A scripted swarm whose every window is half structured: the runs differ only in the first observation.
  const ConfigurationEvaluator half = [](const SwarmParams&) { return 0.5; };
  const double observed = 0.9;
  const TuneResult seeded = ComotTuner(policy, observed).Tune(start, boids, 2, half);
  const TuneResult blind = ComotTuner(policy).Tune(start, boids, 2, half);
  ASSERT_EQ(seeded.trace.size(), 2u);
  ASSERT_EQ(blind.trace.size(), 2u);
  EXPECT_EQ(seeded.trace[0].params, ApplyPerturbation(boids, start, policy.Act(start, observed), omega));
  EXPECT_EQ(blind.trace[0].params, ApplyPerturbation(boids, start, policy.Act(start, 0.0), omega));
  EXPECT_NE(seeded.trace[0].params, blind.trace[0].params);
  // After the first step the tuner acts on the windows it evaluated itself.
  const SwarmParams first = seeded.trace[0].params;
  EXPECT_EQ(seeded.trace[1].params, ApplyPerturbation(boids, first, policy.Act(first, 0.5), omega));
}

TEST(MakeTuner, EachNameMakesThatTunerAndOtherNamesAreRefused) {
  for (std::string_view name : kTunerNames) {
    const Result<TunerKind> kind = ParseTunerName(name);
    ASSERT_TRUE(kind.ok()) << name;
    EXPECT_EQ(MakeTuner(*kind, BundledPolicy(), 1)->name(), name);
  }
  for (std::string_view name : {"annealing", "", "COMOT"}) {
    const Status refused = ParseTunerName(name).status();
    EXPECT_EQ(refused.code(), Status::Code::kInvalidArgument) << name;
    EXPECT_THAT(refused.message(), HasSubstr("is not one of comot, random_search, hill_climb"));
  }
}

TEST(MakeTuner, BaselinesFollowTheirSeed) {
  const PlatformDescription boids = BoidPlatform();
  Rng rng(5);
  const SwarmParams start = SampleUniform(boids, rng);
  const ConfigurationEvaluator by_wa = [](const SwarmParams& p) { return p[Param::kWa]; };
  for (TunerKind kind : {TunerKind::kRandomSearch, TunerKind::kHillClimb}) {
    const auto trace = [&](uint64_t seed) {
      const TuneResult result = MakeTuner(kind, BundledPolicy(), seed)->Tune(start, boids, 4, by_wa);
      std::vector<SwarmParams> params;
      for (const TuneStep& s : result.trace) params.push_back(s.params);
      return params;
    };
    EXPECT_EQ(trace(4), trace(4)) << kTunerNames[static_cast<size_t>(kind)];
    EXPECT_NE(trace(4), trace(5)) << kTunerNames[static_cast<size_t>(kind)];
  }
}

TEST(Reward, CannotBeGamedByMeasuringARandomSwarmWithLargerRadii) {
  // Random swarms: uniform positions and headings. Larger radii give every agent more neighbours
  // and longer vectors, but no alignment, so the knowledge base must still call them unstructured:
  // at most 10 % of rows (reward ≤ −4; the worst over 20 swarms was 6.5 %).
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    Rng rng(seed);
    SwarmFrame frame;
    frame.Resize(200);
    for (size_t i = 0; i < 200; ++i) {
      frame.x[i] = rng.Uniform(0, 1000);
      frame.y[i] = rng.Uniform(0, 1000);
      const double heading = rng.Uniform(0, 2 * M_PI), speed = rng.Uniform(1, 4);
      frame.vx[i] = speed * std::cos(heading);
      frame.vy[i] = speed * std::sin(heading);
    }
    FeatureExtractor extractor;
    std::vector<double> features;
    for (double radius : {50.0, 100.0, 200.0, 300.0, 400.0, 500.0}) {
      for (double separation : {5.0, 25.0, 100.0}) {
        extractor.Compute(frame, {separation, radius, radius}, &features);
        EXPECT_LE(BundledKnowledgeBase().StructuredFraction(features), 0.1)
            << "swarm " << seed << ", Ra = Rc = " << radius << ", Rs = " << separation;
      }
    }
  }
}

TEST(Baselines, SpendTheBudgetAndKeepTheBestConfiguration) {
  const PlatformDescription boids = BoidPlatform();
  Rng rng(5);
  const SwarmParams start = SampleUniform(boids, rng);
  // A scripted evaluator: reward grows with Wa, so the best configuration is the one with most Wa.
  int calls = 0;
  const ConfigurationEvaluator evaluate = [&calls](const SwarmParams& p) {
    ++calls;
    return p[Param::kWa];
  };
  for (Tuner* tuner : std::initializer_list<Tuner*>{new RandomSearchTuner(1), new HillClimbTuner(1)}) {
    std::unique_ptr<Tuner> owned(tuner);
    calls = 0;
    const TuneResult result = tuner->Tune(start, boids, 10, evaluate);
    EXPECT_EQ(calls, 10) << tuner->name();
    ASSERT_EQ(result.trace.size(), 10u);
    EXPECT_EQ(result.trace.front().params, start) << tuner->name();
    double best = -1;
    for (const TuneStep& s : result.trace) {
      EXPECT_TRUE(Validate(boids, s.params).ok());
      best = std::max(best, s.structured_fraction);
    }
    EXPECT_DOUBLE_EQ(result.chosen[Param::kWa], best) << tuner->name();
  }
}

}  // namespace
}  // namespace comot
