// The paper's experiments (§4) as a library, section by section on one Sphero seed: recordings and
// Table 3's recognition with the ground truth beside them, Fig. 4's growth (the paper's unverified
// loop) with each added behaviour judged, Fig. 8–9's tuning judged three ways, Fig. 6–7's panels,
// determinism, a clear error for a method without its library, and the report's sections.
#include "experiments/paper/paper_experiment.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "experiments/paper/paper_report.h"
#include "robot_gateways/sphero/sphero_swarm.h"
#include "tests/unit/bundled_artefacts.h"

namespace comot::experiments {
namespace {

using ::testing::HasSubstr;

PaperInputs Inputs() {
  return {Bundled().kb, Bundled().policy, Bundled().source, Bundled().presets,
          [](const std::string&) { return std::make_unique<SpheroSwarm>(); }};
}

PaperSpec SmallSpec() {
  PaperSpec spec;
  spec.seeds = {2};
  spec.record_seconds = 15.0;  // the ground truth judges two windows of each recording
  spec.windows = 40;
  spec.sphero_coverage_seconds = 20.0;
  spec.variants = {PaperDefaultOptions()};
  spec.tuned = {Method{}, {Extraction::kOneShot, PaperDefaultOptions()}, {Extraction::kIterative, PaperDefaultOptions()}};
  spec.covered = {Method{}};
  return spec;
}

const TransferLibrary& Judge() {
  static const TransferLibrary judge = *BuildReferenceJudge("sphero", SmallSpec(), Inputs());
  return judge;
}

const SeedResult& SmallRun() {
  static const SeedResult result = *RunPaperSeed("sphero", 2, SmallSpec(), Inputs(), Judge(), [](const std::string&) {});
  return result;
}

bool IsShare(double v) { return v >= 0.0 && v <= 1.0; }

TEST(PaperExperiment, RecognitionHasTheGroundTruthOfEveryFreshRecordingBesideIt) {
  const SeedResult& r = SmallRun();
  EXPECT_EQ(r.platform, "sphero");
  ASSERT_EQ(r.presets.size(), 12u);
  ASSERT_EQ(r.recognition.size(), 3u);  // no transfer, one-shot, iterative
  for (const RecognitionResult& x : r.recognition) EXPECT_EQ(x.scores.behaviour_fractions.size(), 12u) << x.method.Label();
  ASSERT_EQ(r.fresh_ground_truth.size(), 12u);
  ASSERT_EQ(r.fresh_polarisation.size(), 12u);
  for (size_t b = 0; b < 12; ++b) EXPECT_TRUE(IsShare(r.fresh_ground_truth[b])) << r.presets[b].name;
}

TEST(PaperExperiment, GrowthIsThePapersLoopAndEachAddedBehaviourIsJudged) {
  const SeedResult& r = SmallRun();
  ASSERT_EQ(r.growth.size(), 1u);
  // Unverified: every tuned behaviour is added as collective, so six random presets balance in six.
  EXPECT_TRUE(r.growth[0].balanced);
  ASSERT_EQ(r.growth[0].steps.size(), 6u);
  for (const GrowthStep& s : r.growth[0].steps) {
    EXPECT_TRUE(IsShare(s.ground_truth_share)) << s.tuned_from;
    EXPECT_TRUE(IsShare(s.own_fraction));
    EXPECT_TRUE(IsShare(s.judge_fraction));
  }
}

TEST(PaperExperiment, EveryTunedPresetIsJudgedByLibrariesAndByTheGroundTruth) {
  const SeedResult& r = SmallRun();
  ASSERT_EQ(r.tuning.size(), 6u);
  for (const PresetTuning& t : r.tuning) {
    ASSERT_EQ(t.tuned.size(), 3u) << t.preset;
    EXPECT_TRUE(t.untuned.has_coverage);  // the untuned presets always run for the coverage time
    for (size_t m = 0; m < t.tuned.size(); ++m) {
      const BehaviourRun& b = t.tuned[m];
      EXPECT_TRUE(IsShare(b.ground_truth_share));
      EXPECT_EQ(b.collective, b.ground_truth_share >= 0.5);
      EXPECT_LE(std::fabs(b.judge_reward), 5.0 * SmallSpec().windows);
      EXPECT_LE(b.steps, 10);
      EXPECT_EQ(b.has_coverage, m == 0) << "only no transfer is covered";
    }
  }
  ASSERT_FALSE(r.distributions.empty());
  EXPECT_EQ(r.distributions.front().name, "boid source");
}

TEST(PaperExperiment, ASeedRepeatsExactly) {
  const SeedResult again = *RunPaperSeed("sphero", 2, SmallSpec(), Inputs(), Judge(), [](const std::string&) {});
  for (size_t p = 0; p < again.tuning.size(); ++p) {
    for (size_t m = 0; m < again.tuning[p].tuned.size(); ++m) {
      EXPECT_EQ(again.tuning[p].tuned[m].robot_params, SmallRun().tuning[p].tuned[m].robot_params);
      EXPECT_EQ(again.tuning[p].tuned[m].ground_truth_share, SmallRun().tuning[p].tuned[m].ground_truth_share);
    }
  }
}

TEST(PaperExperiment, AMethodWhoseLibraryWasNotBuiltIsAnError) {
  PaperSpec spec = SmallSpec();
  LibraryOptions grounded = PaperDefaultOptions();
  grounded.configuration = ConfigurationTransfer::kGrounded;
  spec.tuned.push_back({Extraction::kOneShot, grounded});
  const Result<SeedResult> r = RunPaperSeed("sphero", 2, spec, Inputs(), Judge(), [](const std::string&) {});
  EXPECT_EQ(r.status().code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(r.status().message(), HasSubstr("no library was built for one-shot robust same_name recognition grounded"));
}

TEST(PaperReport, EverySectionIsWrittenWithTheGroundTruthBesideTheLibraries) {
  PaperProvenance provenance;
  provenance.command = "comotctl paper --quick";
  provenance.platforms = {"sphero"};
  const PaperReport report = RenderPaperReport(SmallSpec(), {SmallRun()}, provenance, "figures");
  for (const std::string section : {"## 1. Feature distributions", "## 2. Recognition", "## 3. Tuning", "## 4. Coverage",
                                    "## 5. Timings", "## Summary"}) {
    EXPECT_THAT(report.markdown, HasSubstr(section));
  }
  EXPECT_THAT(report.markdown, HasSubstr("D. Share of the episode's windows the ground truth calls collective"));
  EXPECT_THAT(report.markdown, HasSubstr("collective windows (ground truth)"));
  EXPECT_THAT(report.markdown, HasSubstr("[outcomes.md](outcomes.md)"));
  EXPECT_FALSE(report.figures.empty());
}

}  // namespace
}  // namespace comot::experiments
