// docs/outcomes.md from synthetic seeds: targets computed from the design's runs and marked met or
// not, the ablation's rows from the named methods, and presets whose label the ground truth does
// not confirm named.
#include "experiments/outcomes/outcome_report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace comot::experiments {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

JudgedRun Run(std::string start, bool collective, double wa = 0.5, double contact = 0.1) {
  JudgedRun r;
  r.start = std::move(start);
  r.collective = collective;
  r.ground_truth_share = collective ? 0.9 : 0.1;
  r.contact_share = contact;
  r.params[Param::kWa] = wa;
  return r;
}

// `collective` of ten tuned runs (five presets, five draws) pass; the library judges at `accuracy`.
MethodOutcome Method(const OutcomeMethod& method, int collective, double accuracy, double wa = 0.5) {
  MethodOutcome m;
  m.method = method;
  for (int i = 0; i < 10; ++i) {
    m.tuned.push_back(Run(i < 5 ? "SR" + std::to_string(i + 1) : "uniform " + std::to_string(i - 4), i < collective, wa));
  }
  m.judge_balanced_accuracy = accuracy;
  m.recognition_vs_paper = 0.96;
  m.recognition_vs_measured = 0.9;
  if (method.extraction == Extraction::kIterative) m.growth = GrowthSummary{7, 1, true, GrowthStop::kBalanced};
  for (int i = 0; i < 4; ++i) {  // live sessions: `collective` of ten decides how many of four swarm
    LiveRun live;
    live.steps = 10;
    live.windows_to_collective = i < 2 ? std::optional<int>(3 + i) : std::nullopt;
    live.result = Run("SR1", i < collective * 4 / 10);
    m.live.push_back(live);
  }
  return m;
}

PlatformOutcomes Sphero(int design_collective, double design_wa) {
  PlatformOutcomes p{"sphero", "Sphero BOLT", {}};
  for (uint64_t seed : {1, 2}) {
    SeedOutcome s;
    s.platform = "spherobolt";
    s.seed = seed;
    for (int i = 0; i < 10; ++i) s.untuned.push_back(Run("x", false));
    for (const OutcomeMethod& m : DefaultOutcomeMethods()) {
      const bool design = m.name == kDesignMethod;
      s.methods.push_back(Method(m, design ? design_collective : m.name == "one-shot, grounded" ? 8 : 2,
                                 design ? 0.9 : m.name == "one-shot, grounded" ? 0.8 : 0.5, design ? design_wa : 0.5));
    }
    // SC6 is judged random on both seeds, SC5 on one of the two only.
    s.presets = {{"SC5", true, seed == 1, seed == 1 ? 0.7 : 0.2}, {"SC6", true, false, 0.1}, {"SR1", false, false, 0.0}};
    p.seeds.push_back(std::move(s));
  }
  return p;
}

std::string Line(const std::string& report, const std::string& start) {
  const size_t at = report.find(start);
  if (at == std::string::npos) return "";
  return report.substr(at, report.find('\n', at) - at);
}

TEST(OutcomeReport, TargetsAreCheckedOnTheDesignsRuns) {
  OutcomeReportContext context;
  context.command = "comotctl outcomes";
  const std::string met = OutcomeReport({Sphero(10, 0.5)}, context);
  EXPECT_THAT(Line(met, "| tuned random configurations collective, Sphero"), HasSubstr("| 100 ± 0 % | **met** |"));
  EXPECT_THAT(Line(met, "| no tuned Sphero behaviour with Wa < 0.1"), HasSubstr("**met**"));
  EXPECT_THAT(Line(met, "| the design's library as a judge, Sphero"), HasSubstr("| 0.90 ± 0.00 | **met** |"));
  EXPECT_THAT(Line(met, "| sphero: judge iterative (verified) ≥ one-shot ≥ no library"), HasSubstr("**met**"));
  EXPECT_THAT(Line(met, "| every verified growth stops by balance"), HasSubstr("2 of 2 balanced, at most 7 iterations"));
  // Platforms that were not run are not measured, never met.
  EXPECT_THAT(Line(met, "| tuned random configurations collective, Pioneer lab"), HasSubstr("not measured"));

  const std::string missed = OutcomeReport({Sphero(7, 0.05)}, context);
  EXPECT_THAT(Line(missed, "| tuned random configurations collective, Sphero"), HasSubstr("| 70 ± 0 % | **not met** |"));
  EXPECT_THAT(Line(missed, "| no tuned Sphero behaviour with Wa < 0.1"), HasSubstr("least Wa 0.050 | **not met**"));
  EXPECT_THAT(Line(missed, "| sphero: tuned collective iterative (verified) ≥ one-shot ≥ no library"),
              HasSubstr("**not met**"));
}

TEST(OutcomeReport, TheAblationAndEachPlatformShowTheGroundTruthBesideTheLibrary) {
  const std::string report = OutcomeReport({Sphero(10, 0.5)}, {});
  EXPECT_THAT(Line(report, "| 0 | the paper's path"), HasSubstr("| 20 ± 0 % |"));  // iterative unverified, algorithm1
  EXPECT_THAT(Line(report, "| 3 | + verified growth"), HasSubstr("| 100 ± 0 % |"));
  EXPECT_THAT(Line(report, "| iterative verified, grounded |"), HasSubstr("| 100 ± 0 % | 100 ± 0 % | 90 ± 0 % |"));
  EXPECT_THAT(Line(report, "| iterative verified, grounded |"),
              HasSubstr("7.0 ± 0.0 / 1.0 ± 0.0 / 100 ± 0 % | 100 ± 0 % | median 4, never in 4 of 8 | 0 ± 0 % |"));
  EXPECT_THAT(Line(report, "| sphero: live tuning's answer collective"), HasSubstr("100 ± 0 % / 75 ± 0 % / 0 ± 0 % | **met**"));
  EXPECT_THAT(report, HasSubstr("iterative 419.75 ± 5.91"));  // the paper's figure beside ours
  EXPECT_THAT(report, HasSubstr("SC6 (paper: collective, collective windows 10 ± 0 %, disagrees on 2 of 2 seeds)"));
  EXPECT_THAT(report, HasSubstr("SC5 (paper: collective"));  // one of two seeds is half
  EXPECT_THAT(report, Not(HasSubstr("SR1 (paper")));
}

}  // namespace
}  // namespace comot::experiments
