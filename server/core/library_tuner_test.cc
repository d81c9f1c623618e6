// LibraryTuner: no tuning without a library, bounded deterministic results through one, input
// checks, and many concurrent callers.
#include "server/core/library_tuner.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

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
  EXPECT_THAT(s.message(), HasSubstr("platform spherobolt has no library yet"));
}

TEST_F(TuningTest, ATunedConfigurationIsWithinTheRobotsBoundsAndRepeatable) {
  BuildLibrary();
  Result<TuneOutcome> tuned = core().tuning().Tune(Request());
  ASSERT_TRUE(tuned.ok()) << tuned.status().message();
  EXPECT_TRUE(Validate(SpheroPlatform(), tuned->robot_params).ok());
  EXPECT_TRUE(Validate(BoidPlatform(), tuned->boid_params).ok());
  EXPECT_TRUE(Validate(BoidPlatform(), tuned->boid_start_params).ok());
  EXPECT_NE(tuned->robot_params, Behaviour(kSphero, "SR1").params);
  EXPECT_EQ(tuned->steps, kMaxTuneBudget);
  ASSERT_EQ(tuned->reward_trace.size(), static_cast<size_t>(kMaxTuneBudget));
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
  EXPECT_EQ(observer_.steps, 2 * kMaxTuneBudget + 3);
}

TEST_F(TuningTest, RecentFramesAreJudgedThroughTheLibrary) {
  BuildLibrary();
  TuneRequest request = Request("SC2");
  request.recent_frames = RecordSphero(request.current_params, kTestTicks, 5).frames;
  Result<TuneOutcome> tuned = core().tuning().Tune(request);
  ASSERT_TRUE(tuned.ok()) << tuned.status().message();
  ASSERT_TRUE(tuned->recent_structured_fraction.has_value());
  EXPECT_GE(*tuned->recent_structured_fraction, 0.0);
  EXPECT_LE(*tuned->recent_structured_fraction, 1.0);
}

TEST_F(TuningTest, BadRequestsNameTheField) {
  BuildLibrary();
  TuneRequest outside = Request();
  outside.current_params[Param::kRs] = 500;
  EXPECT_THAT(core().tuning().Tune(outside).status().message(), HasSubstr("current_params: Rs = 500 is outside"));
  for (int budget : {0, kMaxTuneBudget + 1}) {
    TuneRequest r = Request();
    r.budget = budget;
    EXPECT_THAT(core().tuning().Tune(r).status().message(), HasSubstr("budget must be within [1, 10]"));
  }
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
