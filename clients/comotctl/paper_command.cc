// `comotctl paper`: the paper's experiments (§4) on both platform simulations over several seeds,
// seeds running in parallel, written as a Markdown report with SVG figures (`make paper`).
#include <atomic>
#include <chrono>
#include <ctime>
#include <exception>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <thread>

#include "clients/comotctl/cli_support.h"
#include "clients/comotctl/commands.h"
#include "clients/comotctl/platforms.h"
#include "experiments/paper/paper_experiment.h"
#include "experiments/paper/paper_report.h"

namespace comot::cli {
namespace {

using experiments::Extraction;
using experiments::Method;
using experiments::PaperDefaultOptions;
using experiments::PaperInputs;
using experiments::PaperProvenance;
using experiments::PaperReport;
using experiments::PaperSpec;
using experiments::SeedResult;

struct PaperFlags {
  std::string out = "docs/results.md";
  int seeds = 5;
  bool quick = false;
  int threads = 0;
};

LibraryOptions Options(TransferMode mode, SimilarFeature selection, FeatureView view, ConfigurationTransfer c) {
  LibraryOptions o;
  o.transfer.mode = mode;
  o.transfer.selection = selection;
  o.view = view;
  o.configuration = c;
  return o;
}

// Every combination Table 3 compares: mode × selection × view × configuration transfer.
std::vector<LibraryOptions> AllVariants() {
  std::vector<LibraryOptions> variants;
  for (TransferMode mode : {TransferMode::kRobust, TransferMode::kPaper}) {
    for (SimilarFeature s : {SimilarFeature::kSameName, SimilarFeature::kMinKld, SimilarFeature::kMaxKld}) {
      for (FeatureView view : {FeatureView::kRecognition, FeatureView::kRaw12}) {
        for (ConfigurationTransfer c : {ConfigurationTransfer::kAlgorithm1, ConfigurationTransfer::kBounds}) {
          variants.push_back(Options(mode, s, view, c));
        }
      }
    }
  }
  return variants;
}

PaperSpec MakeSpec(const PaperFlags& f) {
  PaperSpec spec;
  for (int s = 1; s <= f.seeds; ++s) spec.seeds.push_back(static_cast<uint64_t>(s));
  const std::vector<ConfigurationTransfer> configurations =
      f.quick ? std::vector<ConfigurationTransfer>{ConfigurationTransfer::kAlgorithm1}
              : std::vector<ConfigurationTransfer>{ConfigurationTransfer::kAlgorithm1, ConfigurationTransfer::kBounds};
  spec.variants = f.quick ? std::vector<LibraryOptions>{} : AllVariants();
  spec.tuned = {Method{}};
  for (Extraction e : {Extraction::kOneShot, Extraction::kIterative}) {
    for (TransferMode mode : {TransferMode::kRobust, TransferMode::kPaper}) {
      for (ConfigurationTransfer c : configurations) {
        const LibraryOptions o = Options(mode, SimilarFeature::kSameName, FeatureView::kRecognition, c);
        spec.tuned.push_back({e, o});
        if (f.quick && e == Extraction::kOneShot) spec.variants.push_back(o);
      }
    }
  }
  spec.covered = {Method{}, {Extraction::kOneShot, PaperDefaultOptions()}, {Extraction::kIterative, PaperDefaultOptions()}};
  if (f.quick) {
    spec.record_seconds = 10.0;
    spec.windows = 20;
    spec.pioneer_coverage_seconds = spec.sphero_coverage_seconds = 20.0;
  }
  return spec;
}

// A progress bar several threads report to.
class SharedProgress {
 public:
  explicit SharedProgress(int64_t total) : bar_("paper", "steps"), total_(total) {}
  void Done(const std::string& what) {
    const std::lock_guard lock(mutex_);
    bar_.Update(++done_, total_, what);
  }
  void Finish() { bar_.Finish(); }

 private:
  std::mutex mutex_;
  ProgressBar bar_;
  int64_t done_ = 0, total_;
};

PaperProvenance Describe(const PaperFlags& f, const KnowledgeBase& kb, const ComotPolicy& policy,
                         const SourceStatistics& source) {
  PaperProvenance p;
  p.command = "comotctl paper --out " + f.out + " --seeds " + std::to_string(f.seeds) + (f.quick ? " --quick" : "");
  const nlohmann::json& data = kb.provenance().value("data", nlohmann::json::object());
  p.knowledge_base = "hash " + kb.HashHex() + ", " + std::string(ViewName(kb.view())) + " view, " +
                     std::to_string(kb.tree().LeafCount()) + " rules, rater " +
                     data.value("rater", nlohmann::json::object()).value("kind", "?") + ", data set seed " +
                     std::to_string(data.value("seed", 0)) + " (bundled data/knowledge_base.json)";
  p.policy = policy.provenance().value("algorithm", "?") + ", " + std::to_string(policy.provenance().value("episodes", 0)) +
             " episodes, seed " + std::to_string(policy.provenance().value("seed", 0)) + ", trained on knowledge base " +
             policy.knowledge_base_hash() + " (bundled data/comot_policy.json)";
  p.source_statistics = "id " + source.Id() + ", " + std::to_string(source.provenance.value("rows", 0)) +
                        " boid rows of seed " + std::to_string(source.provenance.value("seed", 0)) + ", rater " +
                        source.provenance.value("rater", "?") + ", mixed class-balanced (bundled data/source_statistics.json)";
  for (const std::string name : {"pioneer", "sphero"}) {
    if (KnownPlatform(name)) p.platforms.push_back(name);
  }
  p.quick = f.quick;
  return p;
}

void WriteReport(const PaperFlags& f, const PaperReport& report) {
  const std::filesystem::path out(f.out);
  const std::filesystem::path figures = out.parent_path() / "figures";
  std::filesystem::create_directories(figures);
  for (const auto& [name, svg] : report.figures) WriteFile((figures / name).string(), svg);
  WriteFile(f.out, report.markdown);
}

void RunPaper(const PaperFlags& f) {
  const auto started = std::chrono::steady_clock::now();
  const KnowledgeBase kb = LoadKnowledgeBase("");
  const ComotPolicy policy = LoadPolicy("", kb);
  const SourceStatistics source = LoadSourceStatistics("");
  const PaperSpec spec = MakeSpec(f);
  PaperProvenance provenance = Describe(f, kb, policy, source);
  provenance.threads = f.threads > 0 ? f.threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const PaperInputs in{kb, policy, source, BundledPresets(), [](const std::string& name) { return MakePlatform(name); }};
  const std::vector<std::string>& platforms = provenance.platforms;
  if (platforms.size() < 2) std::cerr << "comotctl paper: this build has no Pioneer simulation; Sphero only\n";

  int64_t steps = 0;
  for (const std::string& name : platforms) {
    steps += 1 + static_cast<int64_t>(spec.seeds.size()) *
                     experiments::StepsPerSeed(spec, MakePlatform(name)->description(), BundledPresets());
  }
  SharedProgress progress(steps);
  std::vector<TransferLibrary> judges(platforms.size());
  RunParallel(platforms.size(), provenance.threads, [&](size_t p) {
    judges[p] = Require(experiments::BuildReferenceJudge(platforms[p], spec, in), platforms[p] + " reference judge");
    progress.Done(platforms[p] + ": reference judge");
  });
  // Pioneer seeds first: they take longest, so the workers finish together.
  std::vector<SeedResult> results(platforms.size() * spec.seeds.size());
  RunParallel(results.size(), provenance.threads, [&](size_t task) {
    const size_t p = task / spec.seeds.size();
    const uint64_t seed = spec.seeds[task % spec.seeds.size()];
    const std::string where = platforms[p] + " seed " + std::to_string(seed) + ": ";
    results[task] = Require(experiments::RunPaperSeed(platforms[p], seed, spec, in, judges[p],
                                                      [&](const std::string& what) { progress.Done(where + what); }),
                            where + "paper experiment");
  });
  progress.Finish();
  provenance.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  provenance.cpu_seconds = static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
  const PaperReport report = experiments::RenderPaperReport(spec, results, provenance, "figures");
  WriteReport(f, report);
  std::cout << "paper experiments: " << platforms.size() << " platform(s) x " << spec.seeds.size() << " seed(s) in "
            << FormatSeconds(provenance.wall_seconds) << " -> " << f.out << " (+" << report.figures.size()
            << " figures)\n";
}

}  // namespace

void AddPaperCommands(CLI::App& app, const GlobalOptions&) {
  auto flags = std::make_shared<PaperFlags>();
  CLI::App* paper = app.add_subcommand("paper", "The paper's experiments (Fig. 6-9, Tables 3-4, timings) on both platforms");
  paper->add_option("--out", flags->out, "Markdown report; figures go to figures/ beside it")->capture_default_str();
  CLI::Option* seeds = paper->add_option("--seeds", flags->seeds, "Seeds 1..N (default 5, 1 with --quick)")
                           ->capture_default_str()->check(CLI::Range(1, 100));
  paper->add_flag("--quick", flags->quick,
                  "Smoke run: 1 seed, default-option libraries only, 10 s recordings, 20-window episodes");
  paper->add_option("--threads", flags->threads, "Worker threads (0: one per core)")->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  paper->callback([flags, seeds] {
    if (flags->quick && seeds->count() == 0) flags->seeds = 1;
    RunPaper(*flags);
  });
}

}  // namespace comot::cli
