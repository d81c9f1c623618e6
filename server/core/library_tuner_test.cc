// LibraryTuner: no tuning without a library, bounded deterministic results through one, the
// baselines, recent frames as CoMoT's first observation, input checks, and many concurrent callers.
#include "server/core/library_tuner.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "engine/tuning/comot_policy.h"
#include "engine/tuning/tuning_environment.h"
#include "server/core/core_test_support.h"

namespace comot {
namespace {

using ::testing::HasSubstr;

class TuneCounter : public CoreObserver {
 public:
  void OnTune(double seconds, int tune_steps) override {
    EXPECT_GT(seconds, 0.0);
    tunes += 1;
    steps += tune_steps;
  }
  std::atomic<int> tunes{0}, steps{0};
};

class TuningTest : public CoreTest {
 protected:
  void SetUp() override {
    ServiceCoreOptions options;
    options.observer = &observer_;
    Restart(options);
  }

  TuneCounter observer_;

  TuneRequest Request(std::string_view preset = "SR1", std::uint64_t seed = 3) {
    TuneRequest request;
    request.platform = std::string(kSphero);
    request.current_params = Behaviour(kSphero, preset).params;
    request.seed = seed;
    return request;
  }
  void BuildLibrary() {
    IngestPresetWindows();
    ASSERT_TRUE(core().libraries().RebuildLibrary(kSphero, {}, true).ok());
  }
};

TEST_F(TuningTest, TuningNeedsALibrary) {
  const Status s = core().tuning().Tune(Request()).status();
  EXPECT_EQ(s.code(), Status::Code::kFailedPrecondition);
  EXPECT_THAT(s.message(), HasSubstr("platform spherobolt has no active library version"));
  // A bad argument is one whatever the platform's state.
  TuneRequest unknown_tuner = Request();
  unknown_tuner.tuner = "annealing";
  EXPECT_EQ(core().tuning().Tune(unknown_tuner).status().code(), Status::Code::kInvalidArgument);
}

TEST_F(TuningTest, ATunedConfigurationIsWithinTheRobotsBoundsAndRepeatable) {
  BuildLibrary();
  Result<TuneOutcome> tuned = core().tuning().Tune(Request());
  ASSERT_TRUE(tuned.ok()) << tuned.status().message();
  EXPECT_TRUE(Validate(SpheroPlatform(), tuned->robot_params).ok());
  EXPECT_TRUE(Validate(BoidPlatform(), tuned->boid_params).ok());
  EXPECT_TRUE(Validate(BoidPlatform(), tuned->boid_start_params).ok());
  EXPECT_NE(tuned->robot_params, Behaviour(kSphero, "SR1").params);
  EXPECT_EQ(tuned->tuner, "comot");
  EXPECT_EQ(tuned->steps, kDefaultTuneBudget);
  ASSERT_EQ(tuned->reward_trace.size(), static_cast<size_t>(kDefaultTuneBudget));
  for (double r : tuned->reward_trace) {
    EXPECT_GE(r, -5.0);
    EXPECT_LE(r, 5.0);
  }
  EXPECT_EQ(tuned->library_version, 1);
  EXPECT_GT(tuned->seconds, 0.0);
  EXPECT_FALSE(tuned->recent_structured_fraction.has_value());

  Result<TuneOutcome> again = core().tuning().Tune(Request());
  EXPECT_EQ(again->robot_params, tuned->robot_params);
  EXPECT_EQ(again->reward_trace, tuned->reward_trace);

  TuneRequest short_budget = Request();
  short_budget.budget = 3;
  short_budget.library_version = 1;
  EXPECT_EQ(core().tuning().Tune(short_budget)->steps, 3);
  EXPECT_EQ(observer_.tunes, 3);
  EXPECT_EQ(observer_.steps, 2 * kDefaultTuneBudget + 3);

  TuneRequest longest = Request();
  longest.budget = kMaxTuneBudget;
  EXPECT_EQ(core().tuning().Tune(longest)->steps, kMaxTuneBudget);
}

TEST_F(TuningTest, TheBaselinesRunOnTheSameSwarmAndFollowTheSeed) {
  BuildLibrary();
  const Result<TuneOutcome> comot = core().tuning().Tune(Request());
  ASSERT_TRUE(comot.ok()) << comot.status().message();
  std::vector<double> first_rewards;
  for (const char* name : {"random_search", "hill_climb"}) {
    TuneRequest request = Request();
    request.tuner = name;
    Result<TuneOutcome> tuned = core().tuning().Tune(request);
    ASSERT_TRUE(tuned.ok()) << name << ": " << tuned.status().message();
    EXPECT_EQ(tuned->tuner, name);
    EXPECT_EQ(tuned->steps, kDefaultTuneBudget) << name;
    EXPECT_TRUE(Validate(SpheroPlatform(), tuned->robot_params).ok()) << name;
    EXPECT_EQ(tuned->boid_start_params, comot->boid_start_params) << name;
    EXPECT_NE(tuned->reward_trace, comot->reward_trace) << name;
    EXPECT_EQ(core().tuning().Tune(request)->reward_trace, tuned->reward_trace) << name;
    request.seed += 1;
    EXPECT_NE(core().tuning().Tune(request)->reward_trace, tuned->reward_trace) << name;
    first_rewards.push_back(tuned->reward_trace.front());
  }
  // Both baselines spend their first window on the start configuration, on the swarm the seed placed.
  EXPECT_EQ(first_rewards[0], first_rewards[1]);
}

TEST_F(TuningTest, RecentFramesJudgedThroughTheLibraryAreCoMoTsFirstObservation) {
  BuildLibrary();
  TuneRequest blind = Request("SC2");
  blind.budget = 1;  // the one step is the configuration chosen
  TuneRequest seeded = blind;
  seeded.recent_frames = RecordSphero(seeded.current_params, kTestTicks, 5).frames;
  Result<TuneOutcome> tuned = core().tuning().Tune(seeded);
  ASSERT_TRUE(tuned.ok()) << tuned.status().message();
  ASSERT_TRUE(tuned->recent_structured_fraction.has_value());
  const double f = *tuned->recent_structured_fraction;
  ASSERT_GT(f, 0.0);  // the collective SC2 looks structured, so f differs from "nothing observed"
  EXPECT_LE(f, 1.0);

  const ComotPolicy& policy = BundledArtefacts().policy;
  const PlatformDescription boids = BoidPlatform();
  const SwarmParams start = tuned->boid_start_params;
  const SwarmParams omega = ActionScale(boids, policy.omega_fraction());
  EXPECT_EQ(tuned->boid_params, ApplyPerturbation(boids, start, policy.Act(start, f), omega));
  Result<TuneOutcome> again = core().tuning().Tune(seeded);
  EXPECT_EQ(again->boid_params, tuned->boid_params);
  EXPECT_EQ(again->robot_params, tuned->robot_params);
  EXPECT_EQ(again->reward_trace, tuned->reward_trace);

  Result<TuneOutcome> without = core().tuning().Tune(blind);
  ASSERT_TRUE(without.ok()) << without.status().message();
  EXPECT_FALSE(without->recent_structured_fraction.has_value());
  EXPECT_EQ(without->boid_start_params, start);
  EXPECT_EQ(without->boid_params, ApplyPerturbation(boids, start, policy.Act(start, 0.0), omega));
  EXPECT_NE(without->boid_params, tuned->boid_params);

  // The baselines do not observe: the frames change nothing for them but the report.
  seeded.tuner = blind.tuner = "hill_climb";
  seeded.budget = blind.budget = 3;
  Result<TuneOutcome> climbed = core().tuning().Tune(seeded);
  EXPECT_EQ(climbed->recent_structured_fraction, f);
  EXPECT_EQ(climbed->robot_params, core().tuning().Tune(blind)->robot_params);
}

TEST_F(TuningTest, BadRequestsNameTheField) {
  BuildLibrary();
  TuneRequest outside = Request();
  outside.current_params[Param::kRs] = 500;
  EXPECT_THAT(core().tuning().Tune(outside).status().message(), HasSubstr("current_params: Rs = 500 is outside"));
  for (int budget : {0, kMaxTuneBudget + 1}) {
    TuneRequest r = Request();
    r.budget = budget;
    EXPECT_THAT(core().tuning().Tune(r).status().message(), HasSubstr("budget must be within [1, 100]"));
  }
  TuneRequest tuner = Request();
  tuner.tuner = "annealing";
  const Status unknown = core().tuning().Tune(tuner).status();
  EXPECT_EQ(unknown.code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(unknown.message(), HasSubstr("tuner: 'annealing' is not one of comot, random_search, hill_climb"));
  TuneRequest frames = Request();
  frames.recent_frames = RecordSphero(frames.current_params, 5, 1).frames;
  frames.recent_frames[2].swarm.Resize(1);
  EXPECT_THAT(core().tuning().Tune(frames).status().message(), HasSubstr("recent_frames[2].robots has 1 entries"));
  TuneRequest version = Request();
  version.library_version = 7;
  EXPECT_EQ(core().tuning().Tune(version).status().code(), Status::Code::kNotFound);
  TuneRequest platform = Request();
  platform.platform = "roomba";
  EXPECT_EQ(core().tuning().Tune(platform).status().code(), Status::Code::kNotFound);
}

TEST_F(TuningTest, EightThreadsTuneAtOnceAndGetWhatOneWouldGet) {
  BuildLibrary();
  const std::vector<std::string> presets = {"SR1", "SR2", "SR3", "SR4", "SR5", "SR6", "SC1", "SC2"};
  std::vector<TuneOutcome> alone;
  for (size_t i = 0; i < presets.size(); ++i) alone.push_back(*core().tuning().Tune(Request(presets[i], i)));

  std::vector<std::vector<Result<TuneOutcome>>> results(presets.size());
  std::vector<std::thread> threads;
  for (size_t i = 0; i < presets.size(); ++i) {
    threads.emplace_back([&, i] {
      const TuneRequest request = Request(presets[i], i);
      for (int k = 0; k < 3; ++k) results[i].push_back(core().tuning().Tune(request));
    });
  }
  for (std::thread& t : threads) t.join();
  for (size_t i = 0; i < presets.size(); ++i) {
    for (const Result<TuneOutcome>& r : results[i]) {
      ASSERT_TRUE(r.ok()) << r.status().message();
      EXPECT_EQ(r->robot_params, alone[i].robot_params) << presets[i];
      EXPECT_EQ(r->reward_trace, alone[i].reward_trace) << presets[i];
    }
  }
}

}  // namespace
}  // namespace comot
