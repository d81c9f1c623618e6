// The outcome experiment on the Sphero simulation: paired runs, verdicts that are the ground
// truth's, libraries judged on one shared set of fresh runs, determinism per seed, and the design
// making tuned configurations swarm where no library does not.
#include "experiments/outcomes/outcome_experiment.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "robot_gateways/sphero/sphero_swarm.h"
#include "tests/unit/bundled_artefacts.h"

namespace comot::experiments {
namespace {

using ::testing::HasSubstr;

OutcomeInputs SpheroInputs() {
  static const std::vector<Preset> sphero = PresetsOf(Bundled().presets, "spherobolt");
  return {Bundled().kb, Bundled().policy, Bundled().source, sphero, [] { return std::make_unique<SpheroSwarm>(); }};
}

OutcomeSpec SmallSpec() {
  OutcomeSpec spec;
  spec.uniform_starts = 2;
  spec.episode_windows = 40;  // 100 s of Sphero time: 36 windows after the transient
  spec.max_growth_iterations = 6;
  spec.methods = {DefaultOutcomeMethods().front(), DefaultOutcomeMethods().back()};  // no library, the design
  return spec;
}

const SeedOutcome& SmallRun() {
  static const SeedOutcome outcome = *RunOutcomeSeed(3, SmallSpec(), SpheroInputs());
  return outcome;
}

TEST(OutcomeExperiment, EveryMethodTunesTheSameStartsAndEachVerdictIsTheGroundTruths) {
  const SeedOutcome& out = SmallRun();
  EXPECT_EQ(out.platform, "spherobolt");
  ASSERT_EQ(out.untuned.size(), 8u);  // six random presets and two uniform draws
  EXPECT_EQ(out.untuned.front().start, "SR1");
  EXPECT_EQ(out.untuned.back().start, "uniform 2");
  ASSERT_EQ(out.methods.size(), 2u);
  for (const MethodOutcome& m : out.methods) {
    ASSERT_EQ(m.tuned.size(), out.untuned.size()) << m.method.name;
    for (size_t s = 0; s < m.tuned.size(); ++s) {
      EXPECT_EQ(m.tuned[s].start, out.untuned[s].start);
      EXPECT_EQ(m.tuned[s].collective, m.tuned[s].ground_truth_share >= 0.5);  // the Sphero's min_window_share
      EXPECT_GE(m.tuned[s].contact_share, 0.0);
      EXPECT_LE(m.tuned[s].contact_share, 1.0);
    }
    // Both libraries judged the same fresh windows: 8 untuned and 16 tuned runs of 36 windows each.
    EXPECT_EQ(m.judge_windows, 24 * 36) << m.method.name;
    EXPECT_GE(m.judge_balanced_accuracy, 0.0);
    EXPECT_LE(m.judge_balanced_accuracy, 1.0);
  }
  for (const MethodOutcome& m : out.methods) {
    ASSERT_EQ(m.live.size(), out.untuned.size()) << m.method.name;
    for (const LiveRun& l : m.live) {
      EXPECT_GE(l.steps, 1);
      EXPECT_LE(l.steps, SmallSpec().live_steps);
      if (l.windows_to_collective) {
        EXPECT_LE(*l.windows_to_collective, l.steps);
      }
      EXPECT_EQ(l.result.collective, l.result.ground_truth_share >= 0.5);
    }
  }
  EXPECT_FALSE(out.methods[0].growth.has_value());
  ASSERT_TRUE(out.methods[1].growth.has_value());
  EXPECT_GE(out.methods[1].growth->iterations, 1);
  ASSERT_EQ(out.presets.size(), 12u);
  for (const SeedOutcome::PresetVerdict& p : out.presets) {
    EXPECT_EQ(p.paper_collective, p.name.rfind("SC", 0) == 0) << p.name;
    EXPECT_EQ(p.measured_collective, p.ground_truth_share >= 0.5) << p.name;
  }
}

// Issue 12's outcome on one seed: through the design, tuned random configurations swarm by the
// ground truth; read as boid values without a library, they do not.
TEST(OutcomeExperiment, TheDesignMakesTunedSpherosSwarmWhereNoLibraryDoesNot) {
  const SeedOutcome& out = SmallRun();
  const auto share = [](const MethodOutcome& m) {
    double collective = 0;
    for (const JudgedRun& r : m.tuned) collective += r.collective ? 1 : 0;
    return collective / static_cast<double>(m.tuned.size());
  };
  EXPECT_GE(share(out.methods[1]), 0.85);
  EXPECT_LT(share(out.methods[0]), share(out.methods[1]));
  for (const JudgedRun& r : out.methods[1].tuned) EXPECT_GE(r.params[Param::kWa], 0.1) << r.start;
  EXPECT_GT(out.methods[1].judge_balanced_accuracy, out.methods[0].judge_balanced_accuracy);
  // With the robots in the loop too.
  const auto live_share = [](const MethodOutcome& m) {
    double collective = 0;
    for (const LiveRun& l : m.live) collective += l.result.collective ? 1 : 0;
    return collective / static_cast<double>(m.live.size());
  };
  EXPECT_LT(live_share(out.methods[0]), live_share(out.methods[1]));
}

TEST(OutcomeExperiment, ASeedRepeatsExactlyAndAnotherSeedDiffers) {
  OutcomeSpec spec = SmallSpec();
  spec.uniform_starts = 1;
  spec.episode_windows = 8;
  spec.methods = {DefaultOutcomeMethods()[3]};  // one-shot, grounded: no growth, quick
  const SeedOutcome a = *RunOutcomeSeed(5, spec, SpheroInputs());
  const SeedOutcome b = *RunOutcomeSeed(5, spec, SpheroInputs());
  const SeedOutcome c = *RunOutcomeSeed(6, spec, SpheroInputs());
  ASSERT_EQ(a.methods.size(), 1u);
  for (size_t s = 0; s < a.untuned.size(); ++s) {
    EXPECT_EQ(a.methods[0].tuned[s].params, b.methods[0].tuned[s].params);
    EXPECT_EQ(a.methods[0].tuned[s].ground_truth_share, b.methods[0].tuned[s].ground_truth_share);
  }
  EXPECT_EQ(a.methods[0].judge_balanced_accuracy, b.methods[0].judge_balanced_accuracy);
  EXPECT_NE(a.untuned.back().params, c.untuned.back().params);  // another uniform draw
}

TEST(OutcomeExperiment, ASpecThatCannotBeJudgedIsRefused) {
  OutcomeSpec spec = SmallSpec();
  spec.methods.clear();
  EXPECT_THAT(RunOutcomeSeed(1, spec, SpheroInputs()).status().message(), HasSubstr("no methods"));
  spec = SmallSpec();
  spec.episode_windows = 4;  // 10 s: all transient
  const Status short_episode = RunOutcomeSeed(1, spec, SpheroInputs()).status();
  EXPECT_EQ(short_episode.code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(short_episode.message(), HasSubstr("ends before the ground truth judges a window"));
  spec = SmallSpec();
  spec.growth_run_seconds = 5;
  EXPECT_THAT(RunOutcomeSeed(1, spec, SpheroInputs()).status().message(), HasSubstr("must last at least"));

  OutcomeInputs unjudged = SpheroInputs();
  unjudged.make_platform = [] {
    struct Unjudged : SpheroSwarm {
      Unjudged() : unjudged_(SpheroSwarm::description()) { unjudged_.collective = CollectiveCriteria{}; }
      const PlatformDescription& description() const override { return unjudged_; }
      PlatformDescription unjudged_;
    };
    return std::unique_ptr<SwarmPlatform>(std::make_unique<Unjudged>());
  };
  EXPECT_EQ(RunOutcomeSeed(1, SmallSpec(), unjudged).status().code(), Status::Code::kFailedPrecondition);
}

}  // namespace
}  // namespace comot::experiments
