// Transfer libraries end to end on small data: boid source statistics from a small generated data
// set, robot data from the Sphero simulation, libraries in both modes, serialisation, growth.
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "data/bundled_data.h"
#include "engine/recognition/dataset_generator.h"
#include "engine/transfer/library_growth.h"
#include "engine/transfer/robot_recognition.h"
#include "engine/tuning/comot_policy.h"
#include "robot_gateways/sphero/sphero_swarm.h"

namespace comot {
namespace {

using ::testing::HasSubstr;

const SourceStatistics& SmallSource() {
  static const SourceStatistics stats = [] {
    DatasetSpec spec;
    spec.target_rows = 60'000;
    spec.threads = 2;
    Result<GeneratedDataset> data = GenerateDataset(spec);
    EXPECT_TRUE(data.ok());
    Result<SourceStatistics> s = ComputeSourceStatistics(data->train, 64, {{"rows", data->train.rows()}});
    EXPECT_TRUE(s.ok()) << s.status().message();
    return *s;
  }();
  return stats;
}

const PlatformDescription& Sphero() {
  static const PlatformDescription d = SpheroSwarm().description();
  return d;
}

const KnowledgeBase& BundledKb() {
  static const KnowledgeBase kb = *KnowledgeBase::FromJson(embedded::KnowledgeBaseJson());
  return kb;
}

std::vector<Preset> SpheroPresets(const std::string& intent) {
  return PresetsOf(*ParsePresets(embedded::PresetsJson()), "spherobolt", intent);
}

RunOnPlatform SpheroRunner() {
  auto swarm = std::make_shared<SpheroSwarm>();
  auto runs = std::make_shared<uint64_t>(0);
  return [swarm, runs](const SwarmParams& params, int ticks) -> Result<Trajectory> {
    swarm->Reset(++*runs);
    return swarm->Run(params, ticks);
  };
}

const RobotDataset& SpheroOneShotData() {
  static const RobotDataset data = *RecordPresets(SpheroPresets(""), SpheroRunner(), 60);
  return data;
}

TEST(SourceStatistics, SerialisationRoundTripsExactlyAndDetectsEdits) {
  const SourceStatistics& s = SmallSource();
  ASSERT_EQ(s.features.size(), 3u);
  const std::string json = s.ToJson();
  Result<SourceStatistics> back = SourceStatistics::FromJson(json);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->ToJson(), json);
  EXPECT_EQ(back->Id(), s.Id());
  const FeatureDistribution& a = s.features.at(FeatureView::kRecognition).structured.features[0];
  const FeatureDistribution& b = back->features.at(FeatureView::kRecognition).structured.features[0];
  EXPECT_EQ(a.mass, b.mass);
  EXPECT_EQ(a.stats.sd, b.stats.sd);

  std::string edited = json;
  const size_t at = edited.find("\"mean\":") + 7;
  edited.insert(at, "1");
  EXPECT_THAT(SourceStatistics::FromJson(edited).status().message(), HasSubstr("does not match the content"));
  EXPECT_THAT(SourceStatistics::FromJson("{\"format\":\"x\"}").status().message(), HasSubstr("'format'"));
}

TEST(SourceStatistics, MixingGivesTheMixtureMoments) {
  const ClassDistributions& c = SmallSource().configurations;
  for (double share : {0.0, 0.3, 0.5, 1.0}) {
    const DistributionSet mixed = Mix(c, share);
    for (size_t f = 0; f < mixed.features.size(); ++f) {
      const FeatureStatistics& s1 = c.structured.features[f].stats;
      const FeatureStatistics& s0 = c.unstructured.features[f].stats;
      EXPECT_NEAR(mixed.features[f].stats.mean, share * s1.mean + (1 - share) * s0.mean, 1e-12);
      double mass = 0;
      for (double m : mixed.features[f].mass) mass += m;
      EXPECT_NEAR(mass, 1.0, 1e-9);
    }
    if (share == 1.0) {
      EXPECT_DOUBLE_EQ(mixed.features[0].stats.sd, c.structured.features[0].stats.sd);
      EXPECT_DOUBLE_EQ(mixed.features[0].stats.min, c.structured.features[0].stats.min);
    }
  }
}

TEST(TransferLibrary, RobotToBoidsAndBackReturnsTheConfigurationWithinOnePercent) {
  // Exact inverse mappings, except where R2B had to clamp: CoMoT searches the boid bounds only, and
  // the robust mode also keeps values within the boid data's range. Such coordinates must sit on a
  // boundary; every other one comes back within 1 % of its range.
  const PlatformDescription sphero = SpheroSwarm().description();
  const PlatformDescription boids = BoidPlatform();
  for (auto [configuration, mode] : {std::pair{ConfigurationTransfer::kBounds, TransferMode::kRobust},
                                     std::pair{ConfigurationTransfer::kAlgorithm1, TransferMode::kRobust},
                                     std::pair{ConfigurationTransfer::kAlgorithm1, TransferMode::kPaper}}) {
    LibraryOptions options;
    options.transfer.mode = mode;
    options.configuration = configuration;
    Result<TransferLibrary> lib = BuildLibrary(SmallSource(), SpheroOneShotData(), Sphero(), options);
    ASSERT_TRUE(lib.ok()) << lib.status().message();
    int round_tripped = 0, clamped = 0;
    for (const RobotBehaviour& b : SpheroOneShotData().behaviours) {
      const SwarmParams boid = lib->ConfigToBoids(b.params, boids);
      ASSERT_TRUE(Validate(boids, boid).ok()) << b.name;
      const SwarmParams back = lib->ConfigToRobot(boid, sphero);
      const SwarmParams unit_back = Normalise(sphero, back), unit = Normalise(sphero, b.params);
      for (int p = 0; p < kParamCount; ++p) {
        const FeatureStatistics& source = lib->config_r2b.features[p].source_stats;
        const double v = boid.values[p];
        const bool on_boundary = v == boids.bounds[p].min || v == boids.bounds[p].max ||
                                 (mode == TransferMode::kRobust && (v == source.min || v == source.max));
        // The bounds mapping is onto: nothing is ever clamped.
        if (configuration == ConfigurationTransfer::kBounds) {
          EXPECT_NEAR(unit_back.values[p], unit.values[p], 1e-9);
        }
        if (std::fabs(unit_back.values[p] - unit.values[p]) <= 0.01) {
          ++round_tripped;
        } else {
          ++clamped;
          EXPECT_TRUE(on_boundary) << ModeName(mode) << " " << b.name << " " << kParamNames[p] << " -> " << v;
        }
      }
    }
    EXPECT_GT(round_tripped, 10 * clamped) << ModeName(mode);
    if (configuration == ConfigurationTransfer::kBounds) {
      EXPECT_EQ(clamped, 0);
    }
  }
}

TEST(TransferLibrary, SerialisationRoundTripsExactly) {
  LibraryOptions options;
  options.transfer.selection = SimilarFeature::kMaxKld;
  options.balance = SourceBalance::kRobotShare;
  Result<TransferLibrary> lib = BuildLibrary(SmallSource(), SpheroOneShotData(), Sphero(), options);
  ASSERT_TRUE(lib.ok());
  const std::string json = lib->ToJson();
  Result<TransferLibrary> back = TransferLibrary::FromJson(json);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->ToJson(), json);
  EXPECT_EQ(back->options.transfer.selection, SimilarFeature::kMaxKld);
  EXPECT_EQ(back->options.balance, SourceBalance::kRobotShare);
  EXPECT_EQ(back->random_behaviours, 6);
  EXPECT_EQ(back->collective_behaviours, 6);
  std::vector<double> a = SpheroOneShotData().behaviours[0].raw_rows, b = a;
  std::vector<double> va(a.size() / kRawFeatureCount * kRecognitionFeatureCount), vb;
  for (size_t r = 0; r < a.size() / kRawFeatureCount; ++r) {
    ProjectRow(FeatureView::kRecognition, a.data() + r * kRawFeatureCount, va.data() + r * kRecognitionFeatureCount);
  }
  vb = va;
  lib->FeaturesToBoids(va.data(), va.size() / kRecognitionFeatureCount);
  back->FeaturesToBoids(vb.data(), vb.size() / kRecognitionFeatureCount);
  EXPECT_EQ(va, vb);
}

TEST(TransferLibrary, MalformedDocumentsAreRejectedNamingTheField) {
  Result<TransferLibrary> lib = BuildLibrary(SmallSource(), SpheroOneShotData(), Sphero(), {});
  ASSERT_TRUE(lib.ok());
  nlohmann::json json = nlohmann::json::parse(lib->ToJson());
  json["mode"] = "quadratic";
  EXPECT_THAT(TransferLibrary::FromJson(json.dump()).status().message(),
              HasSubstr("mode 'quadratic' is not one of paper, robust"));
  json = nlohmann::json::parse(lib->ToJson());
  json["features_r2b"]["features"][2]["kld"] = "x";
  EXPECT_THAT(TransferLibrary::FromJson(json.dump()).status().message(),
              HasSubstr("features_r2b.features[2].kld must be a number, got string"));
  json = nlohmann::json::parse(lib->ToJson());
  json["view"] = "raw12";  // the mappings are of the recognition view
  EXPECT_THAT(TransferLibrary::FromJson(json.dump()).status().message(), HasSubstr("than those of the library's view"));
  EXPECT_THAT(TransferLibrary::FromJson("[]").status().message(), HasSubstr("not a JSON object"));
}

// Every library the builder can make, in every option, reads back as itself: the checks below refuse
// only what no honest export holds.
TEST(TransferLibrary, EveryHonestLibraryPassesTheDocumentChecks) {
  for (ConfigurationTransfer configuration :
       {ConfigurationTransfer::kGrounded, ConfigurationTransfer::kAlgorithm1, ConfigurationTransfer::kBounds}) {
    for (TransferMode mode : {TransferMode::kRobust, TransferMode::kPaper}) {
      for (SimilarFeature selection : {SimilarFeature::kSameName, SimilarFeature::kMinKld, SimilarFeature::kMaxKld}) {
        for (FeatureView view : {FeatureView::kRecognition, FeatureView::kRecognition7, FeatureView::kRaw12}) {
          for (SourceBalance balance : {SourceBalance::kClassBalanced, SourceBalance::kRobotShare}) {
            const LibraryOptions options{{mode, selection}, configuration, view, balance};
            Result<TransferLibrary> lib = BuildLibrary(SmallSource(), SpheroOneShotData(), Sphero(), options);
            ASSERT_TRUE(lib.ok()) << lib.status().message();
            Result<TransferLibrary> back = TransferLibrary::FromJson(lib->ToJson());
            ASSERT_TRUE(back.ok()) << ConfigurationTransferName(configuration) << " " << ModeName(mode) << " "
                                   << SelectionName(selection) << " " << ViewName(view) << " " << BalanceName(balance)
                                   << ": " << back.status().message();
            EXPECT_EQ(back->ToJson(), lib->ToJson());
          }
        }
      }
    }
  }
}

// Forged numbers that parse as JSON (issue 16: mean 1e308, min > max, bins 0 or 10^9, smoothing −1
// each became a library version and changed Tune's answer) are refused, naming the field.
TEST(TransferLibrary, ForgedDocumentsAreRejectedNamingTheField) {
  LibraryOptions options;
  options.configuration = ConfigurationTransfer::kAlgorithm1;
  options.transfer.selection = SimilarFeature::kMinKld;
  Result<TransferLibrary> lib = BuildLibrary(SmallSource(), SpheroOneShotData(), Sphero(), options);
  ASSERT_TRUE(lib.ok());
  const nlohmann::json honest = nlohmann::json::parse(lib->ToJson());
  ASSERT_TRUE(TransferLibrary::FromJson(honest.dump()).ok());
  const int best = honest["features_r2b"]["features"][3]["source"].get<int>();
  const int other = best == 0 ? 1 : 0;
  const std::vector<std::pair<std::function<void(nlohmann::json&)>, std::string>> forgeries = {
      {[](auto& j) { j["features_r2b"]["features"][3]["source_stats"]["mean"] = 1e308; },
       "features_r2b.features[3].source_stats.mean must be a finite number within ±3.40282e+38, got 1e+308"},
      {[](auto& j) { j["config_b2r"]["features"][4]["target_stats"]["min"] = 1e9; },
       "config_b2r.features[4].target_stats.min 1e+09 exceeds max"},
      {[](auto& j) { j["features_b2r"]["features"][0]["source_stats"]["sd"] = -1; },
       "features_b2r.features[0].source_stats.sd must not be below 0, got -1"},
      {[](auto& j) { j["bins"] = 0; }, "bins must be within [2, 4096], got 0"},
      {[](auto& j) { j["features_r2b"]["bins"] = 1'000'000'000; },
       "features_r2b.bins must be within [2, 4096], got 1000000000"},
      {[](auto& j) { j["features_r2b"]["bins"] = 64; },
       "features_r2b.bins must be 50 as the library's options say, got 64"},
      {[](auto& j) { j["smoothing"] = -1; }, "smoothing must be within (0, 1e+06], got -1"},
      {[](auto& j) { j["config_r2b"]["smoothing"] = 0; }, "config_r2b.smoothing must be within (0, 1e+06], got 0"},
      {[](auto& j) { j["features_r2b"]["mode"] = "paper"; },
       "features_r2b.mode must be 'robust' as the library's options say, got 'paper'"},
      {[](auto& j) { j["random_behaviours"] = -3; }, "random_behaviours must be within [0, 2147483647], got -3"},
      {[](auto& j) { j["collective_behaviours"] = 7; },
       "behaviour_names must name the random_behaviours + collective_behaviours (13, at least 1) it was built "
       "from, got 12"},
      {[](auto& j) { j["source_structured_share"] = 0.9; },
       "source_structured_share must be 0.5 for a class_balanced library"},
      {[](auto& j) { j["features_r2b"]["features"][3]["source"] = 11; },
       "features_r2b.features[3].source must be within [0, 10], got 11"},
      {[other](auto& j) { j["features_r2b"]["features"][3]["source"] = other; },
       "features_r2b.features[3].kld is"},
      {[other](auto& j) {
         j["features_r2b"]["features"][3]["source"] = other;
         j["features_r2b"]["features"][3]["kld"] = j["features_r2b"]["divergences"][3][other];
       },
       "features_r2b.features[3].source does not have the smallest divergence of its row (min_kld selection)"},
      {[](auto& j) { j["features_r2b"]["divergences"][2][5] = -0.5; },
       "features_r2b.divergences[2][5] must not be below"},
      {[](auto& j) { j["features_r2b"]["divergences"][2].erase(5); },
       "features_r2b.divergences[2] must hold one KLD per feature (11)"},
      {[](auto& j) { j["config_r2b"]["features"].erase(10); },
       "config_r2b.features must hold one mapping per feature (11)"},
      {[](auto& j) { j["metrics"]["robot_rows"] = 0; }, "metrics.robot_rows must be within [1, "},
      {[](auto& j) { j["metrics"]["mean_feature_kld"] = 0.25; },
       "metrics.mean_feature_kld is 0.25 but the R2B mapping's KLDs average"},
      {[](auto& j) { j["platform"] = "Sphero BOLT"; }, "platform 'Sphero BOLT' must be 1-64 characters"},
      {[](auto& j) { j.erase("source_statistics_id"); }, "source_statistics_id is missing"},
  };
  for (const auto& [forge, message] : forgeries) {
    nlohmann::json forged = honest;
    forge(forged);
    const Status status = TransferLibrary::FromJson(forged.dump()).status();
    EXPECT_EQ(status.code(), Status::Code::kInvalidArgument) << message;
    EXPECT_THAT(status.message(), HasSubstr(message));
  }

  // A grounded library's parameter mappings are scalings with Algorithm 1's default options, whatever
  // the library's own.
  Result<TransferLibrary> grounded = BuildLibrary(SmallSource(), SpheroOneShotData(), Sphero(), {});
  ASSERT_TRUE(grounded.ok());
  nlohmann::json forged = nlohmann::json::parse(grounded->ToJson());
  forged["config_r2b"]["selection"] = "min_kld";
  EXPECT_THAT(TransferLibrary::FromJson(forged.dump()).status().message(),
              HasSubstr("config_r2b.selection must be 'same_name' as every grounded configuration mapping has, got "
                        "'min_kld'"));
}

TEST(TransferLibrary, TheBuilderTakesTheBinsAndSmoothingADocumentMayHold) {
  LibraryOptions options;
  options.transfer.bins = kMaxBins + 1;
  EXPECT_THAT(BuildLibrary(SmallSource(), SpheroOneShotData(), Sphero(), options).status().message(),
              HasSubstr("bins must be within [2, 4096], got 4097"));
  options.transfer.bins = kMaxBins;
  options.transfer.smoothing = 0.0;
  EXPECT_THAT(BuildLibrary(SmallSource(), SpheroOneShotData(), Sphero(), options).status().message(),
              HasSubstr("smoothing must be within (0, 1e+06], got 0"));
  options.transfer.smoothing = kMaxSmoothing;
  Result<TransferLibrary> widest = BuildLibrary(SmallSource(), SpheroOneShotData(), Sphero(), options);
  ASSERT_TRUE(widest.ok()) << widest.status().message();
  EXPECT_TRUE(TransferLibrary::FromJson(widest->ToJson()).ok());
}

TEST(TransferLibrary, RejectsDataItCannotBuildFrom) {
  EXPECT_THAT(BuildLibrary(SmallSource(), RobotDataset{}, Sphero(), {}).status().message(), HasSubstr("no robot behaviours"));
  RobotDataset silent;
  silent.behaviours.push_back({"SR1", false, SpheroPresets("random")[0].params, {}});
  EXPECT_THAT(BuildLibrary(SmallSource(), silent, Sphero(), {}).status().message(), HasSubstr("'SR1' has no telemetry"));
  RobotDataset broken = SpheroOneShotData();
  broken.behaviours[0].raw_rows[5] = NAN;
  EXPECT_THAT(BuildLibrary(SmallSource(), broken, Sphero(), {}).status().message(), HasSubstr("not finite"));
}

TEST(TransferLibrary, ALibraryOfAnotherViewCannotFeedTheKnowledgeBase) {
  LibraryOptions options;
  options.view = FeatureView::kRecognition7;
  Result<TransferLibrary> lib = BuildLibrary(SmallSource(), SpheroOneShotData(), Sphero(), options);
  ASSERT_TRUE(lib.ok());
  EXPECT_EQ(CheckCompatible(BundledKb(), &*lib).code(), Status::Code::kFailedPrecondition);
  options.view = FeatureView::kRaw12;
  Result<TransferLibrary> raw = BuildLibrary(SmallSource(), SpheroOneShotData(), Sphero(), options);
  ASSERT_TRUE(raw.ok());
  EXPECT_TRUE(CheckCompatible(BundledKb(), &*raw).ok());
  const double f = RobotStructuredFraction(SpheroOneShotData().behaviours[0].raw_rows, BundledKb(), &*raw);
  EXPECT_GE(f, 0.0);
  EXPECT_LE(f, 1.0);
}

TEST(LibraryGrowth, TheIterativeLoopTerminatesBalancedAndStoresEveryVersion) {
  const KnowledgeBase& kb = BundledKb();
  const ComotPolicy policy = *ComotPolicy::FromJson(embedded::PolicyJson(), kb, BoidPlatform());
  std::vector<Preset> random = SpheroPresets("random");
  random.resize(3);
  const RunOnPlatform run = SpheroRunner();
  Result<RobotDataset> initial = RecordPresets(random, run, 40);
  ASSERT_TRUE(initial.ok());
  GrowthSpec spec;
  spec.ticks_per_behaviour = 40;
  spec.verification = GrowthVerification::kNone;  // the paper's loop: every tuned behaviour is collective
  spec.explore_every = 0;
  std::vector<int> stored;
  std::vector<int> collective_counts;
  const TunerFactory comot = [&](uint64_t) { return std::make_unique<ComotTuner>(policy); };
  Result<GrowthResult> grown = GrowLibrary(
      SmallSource(), *initial, Sphero(), run, comot, kb, spec,
      [&](const GrowthIteration& it, const RobotDataset& data) {
        stored.push_back(it.iteration);
        collective_counts.push_back(it.library.collective_behaviours);
        EXPECT_EQ(static_cast<int>(data.behaviours.size()), 3 + it.iteration);
        if (it.iteration > 0) {
          EXPECT_EQ(it.tuned_from, random[static_cast<size_t>(it.iteration - 1)].name);
          EXPECT_EQ(it.tuning.boid_trace.size(), 10u);
          EXPECT_TRUE(Validate(SpheroSwarm().description(), it.tuning.robot_chosen).ok());
        }
        return Status::Ok();
      });
  ASSERT_TRUE(grown.ok()) << grown.status().message();
  EXPECT_TRUE(grown->balanced);
  EXPECT_EQ(grown->iterations, 3);
  EXPECT_EQ(stored, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(collective_counts, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(grown->library.random_behaviours, 3);
  EXPECT_EQ(grown->library.collective_behaviours, 3);

  // A failing store (a cancelled job) stops the loop at once and its status comes back.
  int calls = 0;
  Result<GrowthResult> cancelled = GrowLibrary(SmallSource(), *initial, Sphero(), run,
                                               comot, kb, spec, [&](const GrowthIteration& it, const RobotDataset&) {
                                                 ++calls;
                                                 return it.iteration == 1 ? Status::Cancelled("job cancelled")
                                                                          : Status::Ok();
                                               });
  EXPECT_EQ(cancelled.status().code(), Status::Code::kCancelled);
  EXPECT_EQ(calls, 2);
}

// Verified growth: every tuned behaviour is judged by the ground truth on its run and added as
// collective only if it passes; every third iteration explores from a uniform draw.
TEST(LibraryGrowth, VerifiedGrowthAddsOnlyWhatTheGroundTruthCallsCollective) {
  const KnowledgeBase& kb = BundledKb();
  const ComotPolicy policy = *ComotPolicy::FromJson(embedded::PolicyJson(), kb, BoidPlatform());
  const RunOnPlatform run = SpheroRunner();
  Result<RobotDataset> initial = RecordPresets(SpheroPresets("random"), run, 120);
  ASSERT_TRUE(initial.ok());
  GrowthSpec spec;
  spec.library.configuration = ConfigurationTransfer::kGrounded;
  spec.ticks_per_behaviour = 400;  // 100 s: 36 windows after the 10 s transient
  const TunerFactory comot = [&](uint64_t) { return std::make_unique<ComotTuner>(policy); };
  int accepted = 0;
  Result<GrowthResult> grown = GrowLibrary(
      SmallSource(), *initial, Sphero(), run, comot, kb, spec, [&](const GrowthIteration& it, const RobotDataset& data) {
        if (it.iteration == 0) return Status::Ok();
        const RobotBehaviour& added = data.behaviours.back();
        EXPECT_EQ(added.collective, it.added_as_collective);
        EXPECT_EQ(it.added_as_collective,
                  it.ground_truth_share.value_or(-1.0) >= Sphero().collective.min_window_share);
        EXPECT_EQ(it.explored, it.iteration % 3 == 0) << it.iteration;
        EXPECT_EQ(it.tuned_from == "uniform draw", it.explored);
        accepted += it.added_as_collective ? 1 : 0;
        EXPECT_EQ(it.library.collective_behaviours, accepted);
        return Status::Ok();
      });
  ASSERT_TRUE(grown.ok()) << grown.status().message();
  std::printf("verified growth: %d iterations, %d rejected, stop: %s\n", grown->iterations, grown->rejected,
              std::string(GrowthStopName(grown->stop)).c_str());
  EXPECT_EQ(grown->data.collective_count(), accepted);
  EXPECT_EQ(grown->rejected, grown->iterations - accepted);
  EXPECT_TRUE(grown->balanced) << grown->iterations << " iterations, " << grown->rejected << " rejected";
  EXPECT_EQ(grown->stop, GrowthStop::kBalanced);
  EXPECT_LE(grown->iterations, 24);
}

TEST(LibraryGrowth, VerificationNeedsThePlatformsCriteria) {
  PlatformDescription bare = Sphero();
  bare.collective = {};
  Result<RobotDataset> initial = RecordPresets(SpheroPresets("random"), SpheroRunner(), 40);
  ASSERT_TRUE(initial.ok());
  const ComotPolicy policy = *ComotPolicy::FromJson(embedded::PolicyJson(), BundledKb(), BoidPlatform());
  const TunerFactory comot = [&](uint64_t) { return std::make_unique<ComotTuner>(policy); };
  Result<GrowthResult> grown = GrowLibrary(SmallSource(), *initial, bare, SpheroRunner(), comot, BundledKb(), {},
                                           [](const GrowthIteration&, const RobotDataset&) { return Status::Ok(); });
  EXPECT_EQ(grown.status().code(), Status::Code::kFailedPrecondition);
  EXPECT_THAT(grown.status().message(), HasSubstr("describes no collective criteria"));
}

TEST(LibraryGrowth, NeedsRandomBehavioursToStartFrom) {
  RobotDataset only_collective;
  for (const RobotBehaviour& b : SpheroOneShotData().behaviours) {
    if (b.collective) only_collective.behaviours.push_back(b);
  }
  const TunerFactory untuned = [](uint64_t) { return std::make_unique<UntunedTuner>(); };
  Result<GrowthResult> r = GrowLibrary(SmallSource(), only_collective, Sphero(), SpheroRunner(), untuned, BundledKb(), {},
                                       [](const GrowthIteration&, const RobotDataset&) { return Status::Ok(); });
  EXPECT_THAT(r.status().message(), HasSubstr("at least one random behaviour"));
}

}  // namespace
}  // namespace comot
