#include "engine/recognition/dataset_generator.h"

#include <algorithm>
#include <atomic>
#include <thread>

#include "engine/platform/param_sampling.h"

namespace comot {
namespace {

// Salts that separate the random streams of one master seed.
constexpr uint64_t kConfigurationStream = 1;
constexpr uint64_t kSplitStream = 2;
constexpr uint64_t kBalanceStream = 3;

struct ConfigurationResult {
  LabelledDataset windows;
  bool test = false;
};

int WorkerCount(int requested) {
  if (requested > 0) return requested;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

ConfigurationResult RunConfiguration(const DatasetSpec& spec, int64_t index) {
  Rng rng = Rng::Derive(spec.seed ^ kConfigurationStream, static_cast<uint64_t>(index));
  const bool biased = rng.Uniform() < spec.structured_biased_share;
  const SwarmParams params =
      biased ? SampleStructuredBiased(spec.platform, rng) : SampleUniform(spec.platform, rng);
  ConfigurationResult result;
  result.windows = SimulateConfiguration(spec, params, rng.Next());
  result.test = Rng::Derive(spec.seed ^ kSplitStream, static_cast<uint64_t>(index)).Uniform() <
                spec.test_share;
  return result;
}

// Keeps every window of the rarer class and as many randomly chosen windows of the other, at most
// `per_class` of each.
LabelledDataset Balance(const LabelledDataset& data, int64_t per_class, Rng& rng) {
  std::vector<size_t> by_label[2];
  for (size_t w = 0; w < data.windows.size(); ++w) by_label[data.windows[w].label].push_back(w);
  const auto keep = static_cast<size_t>(
      std::min<int64_t>(per_class, static_cast<int64_t>(std::min(by_label[0].size(), by_label[1].size()))));
  std::vector<size_t> chosen;
  for (auto& windows : by_label) {
    for (size_t i = 0; i < keep; ++i) {  // partial Fisher–Yates
      std::swap(windows[i], windows[i + rng.Below(windows.size() - i)]);
    }
    chosen.insert(chosen.end(), windows.begin(), windows.begin() + static_cast<long>(keep));
  }
  std::sort(chosen.begin(), chosen.end());
  return data.Select(chosen);
}

}  // namespace

LabelledDataset SimulateConfiguration(const DatasetSpec& spec, const SwarmParams& params,
                                      uint64_t seed) {
  Rng rng(seed);
  std::vector<int> starts(spec.windows_per_configuration);
  for (int& s : starts) s = static_cast<int>(rng.Below(static_cast<uint64_t>(spec.max_start_tick) + 1));
  std::sort(starts.begin(), starts.end());

  LabelledDataset out;
  out.agents = spec.arena.agents;
  out.ticks_per_window = spec.ticks_per_window;
  out.configurations.push_back(params);
  BoidSimulator sim(spec.arena, params, rng.Next());
  Rater rater(spec.rater);
  std::vector<double> features;
  std::vector<uint8_t> verdicts;
  for (int start : starts) {
    while (sim.tick() < start) sim.Step();
    WindowRecord record;
    record.configuration = 0;
    record.start_tick = start;
    WindowMeasures window;
    for (int t = 0; t < spec.ticks_per_window; ++t) {
      window.Add(rater.Measure(sim.frame(), &verdicts));
      out.agent_labels.insert(out.agent_labels.end(), verdicts.begin(), verdicts.end());
      sim.Step(&features);
      out.features.insert(out.features.end(), features.begin(), features.end());
    }
    record.measures = window.Mean();
    record.label = rater.Structured(record.measures) ? 1 : 0;
    out.windows.push_back(record);
  }
  return out;
}

Result<GeneratedDataset> GenerateDataset(const DatasetSpec& spec, const DatasetProgress& progress) {
  if (spec.target_rows <= 0) return Status::InvalidArgument("target_rows must be positive");
  if (spec.arena.agents <= 0) return Status::InvalidArgument("the swarm needs at least one agent");
  if (spec.ticks_per_window <= 0 || spec.windows_per_configuration <= 0 || spec.max_start_tick < 0) {
    return Status::InvalidArgument("window ticks and windows per configuration must be positive");
  }
  if (spec.test_share < 0.0 || spec.test_share >= 1.0) {
    return Status::InvalidArgument("test_share must be in [0, 1)");
  }
  const int workers = WorkerCount(spec.threads);
  const int64_t rows_per_window = static_cast<int64_t>(spec.arena.agents) * spec.ticks_per_window;
  const int64_t batch = 32LL * workers;
  constexpr int64_t kMaxConfigurations = 2'000'000;

  std::vector<ConfigurationResult> results;
  int64_t counts[2][2] = {{0, 0}, {0, 0}};  // [test][label] windows
  auto balanced_rows = [&] {
    return 2 * rows_per_window * (std::min(counts[0][0], counts[0][1]) + std::min(counts[1][0], counts[1][1]));
  };
  while (balanced_rows() < spec.target_rows) {
    const auto first = static_cast<int64_t>(results.size());
    if (first >= kMaxConfigurations) {
      return Status::FailedPrecondition(
          "could not balance the data set: the sampled configurations are almost all one class");
    }
    results.resize(static_cast<size_t>(first + batch));
    std::atomic<int64_t> next{first};
    std::vector<std::thread> pool;
    for (int w = 0; w < workers; ++w) {
      pool.emplace_back([&] {
        for (int64_t i = next++; i < first + batch; i = next++) {
          results[static_cast<size_t>(i)] = RunConfiguration(spec, i);
        }
      });
    }
    for (auto& t : pool) t.join();
    for (int64_t i = first; i < first + batch; ++i) {
      const ConfigurationResult& r = results[static_cast<size_t>(i)];
      for (const WindowRecord& w : r.windows.windows) ++counts[r.test][w.label];
    }
    if (progress) progress(std::min(balanced_rows(), spec.target_rows), spec.target_rows);
  }

  GeneratedDataset out;
  out.configurations_simulated = static_cast<int64_t>(results.size());
  out.windows_unstructured = counts[0][0] + counts[1][0];
  out.windows_structured = counts[0][1] + counts[1][1];
  LabelledDataset pools[2];
  for (auto& pool : pools) {
    pool.agents = spec.arena.agents;
    pool.ticks_per_window = spec.ticks_per_window;
  }
  for (const ConfigurationResult& r : results) pools[r.test].Append(r.windows);
  results.clear();

  // Trim both splits by the same factor so the total lands on the target.
  const double scale = static_cast<double>(spec.target_rows) / static_cast<double>(balanced_rows());
  Rng rng = Rng::Derive(spec.seed ^ kBalanceStream, 0);
  for (int split = 0; split < 2; ++split) {
    const auto per_class = static_cast<int64_t>(
        static_cast<double>(std::min(counts[split][0], counts[split][1])) * scale + 0.5);
    LabelledDataset& target = split ? out.test : out.train;
    target = Balance(pools[split], per_class, rng);
  }
  return out;
}

}  // namespace comot
