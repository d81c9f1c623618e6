// Transfer-library figures on one core (issue 5 targets):
//  - library build on 4 M boid source rows: summarising the source per class on the recognition view
//    (what `make source-statistics` does once) plus Algorithm 1 in both directions for configurations
//    and features against the robot data (what every rebuild does) — target ≤ 1 s;
//  - transfer throughput: R2B of robot feature rows, values per second — target ≥ 50 M/s — and as a
//    multiple of a plain per-feature affine map over the same values on the same machine;
//  - one robot tuning through the library (R2B → CoMoT ≤ 10 steps on 200 boids → B2R), p50 / p99 over
//    random Sphero configurations — target p99 ≤ 100 ms.
//   transfer_bench [--rows 4000000] [--starts 500]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "engine/common/quantile.h"
#include "data/bundled_data.h"
#include "engine/platform/param_sampling.h"
#include "engine/recognition/dataset_generator.h"
#include "engine/transfer/library_growth.h"
#include "engine/tuning/comot_policy.h"
#include "robot_gateways/sphero/sphero_swarm.h"

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

int Fail(const comot::Status& s) {
  std::fprintf(stderr, "%s\n", s.message().c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace comot;
  int64_t rows = 4'000'000;
  int starts = 500;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::string(argv[i]) == "--rows") rows = std::atoll(argv[i + 1]);
    if (std::string(argv[i]) == "--starts") starts = std::atoi(argv[i + 1]);
  }
  Result<KnowledgeBase> kb = KnowledgeBase::FromJson(embedded::KnowledgeBaseJson());
  if (!kb.ok()) return Fail(kb.status());
  Result<ComotPolicy> policy = ComotPolicy::FromJson(embedded::PolicyJson(), *kb, BoidPlatform());
  if (!policy.ok()) return Fail(policy.status());
  Result<SourceStatistics> bundled = SourceStatistics::FromJson(embedded::SourceStatisticsJson());
  if (!bundled.ok()) return Fail(bundled.status());

  // 4 M source rows: a real generated data set of 1 M rows, repeated (cost per row is what counts).
  DatasetSpec spec;
  spec.target_rows = std::min<int64_t>(rows, 1'000'000);
  Result<GeneratedDataset> generated = GenerateDataset(spec);
  if (!generated.ok()) return Fail(generated.status());
  generated->train.Append(generated->test);
  const LabelledDataset& data = generated->train;
  FeatureTable source{ViewFeatureNames(FeatureView::kRecognition), {}};
  std::vector<uint8_t> labels;
  source.values.reserve(static_cast<size_t>(rows) * kRecognitionFeatureCount);
  double projected[kMaxViewWidth];
  for (int64_t r = 0; static_cast<int64_t>(labels.size()) < rows; r = (r + 1) % data.rows()) {
    ProjectRow(FeatureView::kRecognition, data.row(r), projected);
    source.values.insert(source.values.end(), projected, projected + kRecognitionFeatureCount);
    labels.push_back(data.windows[static_cast<size_t>(r / data.rows_per_window())].label);
  }

  SpheroSwarm sphero;
  uint64_t run_seed = 0;
  const RunOnPlatform run = [&](const SwarmParams& p, int ticks) -> Result<Trajectory> {
    sphero.Reset(++run_seed);
    return sphero.Run(p, ticks);
  };
  const std::vector<Preset> presets = PresetsOf(*ParsePresets(embedded::PresetsJson()), "spherobolt");
  Result<RobotDataset> robot = RecordPresets(presets, run, 120);
  if (!robot.ok()) return Fail(robot.status());

  const auto t_summary = Clock::now();
  Result<ClassDistributions> classes = SummariseByClass(source, labels);
  if (!classes.ok()) return Fail(classes.status());
  const double summary_seconds = SecondsSince(t_summary);
  SourceStatistics stats = *bundled;
  stats.features[FeatureView::kRecognition] = std::move(*classes);
  const auto t_build = Clock::now();
  Result<TransferLibrary> lib = BuildLibrary(stats, *robot, sphero.description(), {});
  if (!lib.ok()) return Fail(lib.status());
  const double build_seconds = SecondsSince(t_build);
  std::printf("library build: source summary of %lld rows x %d features %.0f ms + Algorithm 1 both ways on %lld robot "
              "rows %.2f ms = %.0f ms (target <= 1000 ms; paper ~10 min)\n",
              static_cast<long long>(rows), kRecognitionFeatureCount, 1e3 * summary_seconds,
              static_cast<long long>(lib->metrics.robot_rows), 1e3 * build_seconds,
              1e3 * (summary_seconds + build_seconds));

  std::vector<double> features = FeatureRowTable(*robot, FeatureView::kRecognition).values;
  while (features.size() < 10'000'000) features.insert(features.end(), features.begin(), features.end());
  const size_t n = features.size() / kRecognitionFeatureCount;
  const auto t_apply = Clock::now();
  int repeats = 0;
  do {
    lib->FeaturesToBoids(features.data(), n);
    ++repeats;
  } while (SecondsSince(t_apply) < 1.0);
  const double values_per_second = repeats * static_cast<double>(features.size()) / SecondsSince(t_apply);
  // Absolute rates differ 2–3x between machines of the same kind. The reference is the floor of any
  // per-feature map: the same buffer through y = a·x + b per feature, in place, for as long. Both
  // stream the same values through the same core and memory, so R2B / affine says what R2B's
  // per-value work costs over that floor, largely whatever the machine. Odd passes apply the inverse
  // map, so the values stay in range (one direction repeated drifts to infinity or into denormals).
  double forward_a[kMaxViewWidth], forward_b[kMaxViewWidth], inverse_a[kMaxViewWidth], inverse_b[kMaxViewWidth];
  for (int k = 0; k < kRecognitionFeatureCount; ++k) {
    forward_a[k] = 1.5 + 0.1 * k;
    forward_b[k] = 0.25 * k;
    inverse_a[k] = 1.0 / forward_a[k];
    inverse_b[k] = -forward_b[k] / forward_a[k];
  }
  const auto t_affine = Clock::now();
  int passes = 0;
  do {
    const double* a = passes % 2 == 0 ? forward_a : inverse_a;
    const double* b = passes % 2 == 0 ? forward_b : inverse_b;
    for (size_t r = 0; r < n; ++r) {
      double* row = features.data() + r * kRecognitionFeatureCount;
      for (int k = 0; k < kRecognitionFeatureCount; ++k) row[k] = a[k] * row[k] + b[k];
    }
    ++passes;
  } while (SecondsSince(t_affine) < 1.0);
  const double affine_per_second = passes * static_cast<double>(features.size()) / SecondsSince(t_affine);
  std::printf("transfer: %.1f M values/s R2B (%.1f ns per 11-feature row; target >= 50 M values/s) = %.2f x the "
              "%.1f M values/s of a plain affine map y = a*x + b per feature on this machine\n",
              values_per_second / 1e6, 1e9 * kRecognitionFeatureCount / values_per_second,
              values_per_second / affine_per_second, affine_per_second / 1e6);

  const PlatformDescription robot_platform = sphero.description();
  ComotTuner comot(*policy);
  std::vector<double> latency;
  for (int s = 0; s < starts; ++s) {
    Rng rng(static_cast<uint64_t>(s) + 1);
    const SwarmParams start = SampleUniform(robot_platform, rng);
    const RobotTuning t = TuneRobot(&*lib, robot_platform, start, comot, *kb, {}, rng.Next());
    latency.push_back(1e3 * t.seconds);
  }
  std::printf("robot tuning through the library: p50 %.2f ms  p99 %.2f ms  max %.2f ms (%d Sphero starts, budget 10; "
              "target p99 <= 100 ms; paper < 10 s)\n",
              Quantile(latency, 0.5), Quantile(latency, 0.99), Quantile(latency, 1.0), starts);
  return 0;
}
