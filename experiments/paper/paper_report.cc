#include "experiments/paper/paper_report.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>

#include "engine/common/quantile.h"
#include "experiments/markdown.h"
#include "experiments/paper_reference.h"
#include "experiments/svg_chart.h"

namespace comot::experiments {
namespace {

// Numbers as every report writes them.
std::string Fixed(double value, int decimals) { return MarkdownFixed(value, decimals); }

const std::vector<std::string> kPalette = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                           "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

std::string PlatformTitle(const std::string& platform) {
  return platform == "pioneer" ? "Pioneer 3-DX (Bullet simulation, 8 robots, 10 Hz)"
                               : "Sphero BOLT (simulation, 3 robots, 0.25 s ticks)";
}

// ---- shared helpers ------------------------------------------------------------------------

std::vector<const SeedResult*> OfPlatform(const std::vector<SeedResult>& results, const std::string& platform) {
  std::vector<const SeedResult*> out;
  for (const SeedResult& r : results) {
    if (r.platform == platform) out.push_back(&r);
  }
  return out;
}

// Short column names for tuned methods: selection and view are only named when not the default.
std::string TunedLabel(const Method& m) {
  if (m.extraction == Extraction::kNone) return "no transfer";
  const LibraryOptions d;
  std::string label = ExtractionName(m.extraction) + " " + std::string(ModeName(m.options.transfer.mode)) + " " +
                      std::string(ConfigurationTransferName(m.options.configuration));
  if (m.options.transfer.selection != d.transfer.selection) label += " " + std::string(SelectionName(m.options.transfer.selection));
  if (m.options.view != d.view) label += " " + std::string(ViewName(m.options.view));
  return label;
}

Method DefaultMethod(Extraction e) { return Method{e, PaperDefaultOptions()}; }

int IndexOf(const std::vector<Method>& methods, const Method& m) {
  const auto it = std::find(methods.begin(), methods.end(), m);
  return it == methods.end() ? -1 : static_cast<int>(it - methods.begin());
}

std::string Link(const std::string& figures_link, const std::string& file, const std::string& alt) {
  return "![" + alt + "](" + figures_link + "/" + file + ")\n\n";
}

// "a (1 ± 0.2) > b (0.5 ± 0.1) ≈ c (0.4 ± 0.2)": means in decreasing order; "≈" where two
// neighbours differ by no more than the larger of their spreads.
std::string Ordering(std::vector<std::pair<std::string, Sample>> items, int decimals) {
  std::stable_sort(items.begin(), items.end(), [](const auto& a, const auto& b) { return a.second.Mean() > b.second.Mean(); });
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i) {
      const Sample &a = items[i - 1].second, &b = items[i].second;
      out += a.Mean() - b.Mean() <= std::max(a.Sd(), b.Sd()) ? " ≈ " : " > ";
    }
    out += items[i].first + " (" + items[i].second.Show(decimals) + ")";
  }
  return out;
}

// ---- 1. distributions ----------------------------------------------------------------------

// KLD(source ‖ other) on Algorithm 1's bins and smoothing over both raw ranges: the distance the
// transfer is meant to shrink, in boid units.
double DistanceKld(const FeatureDistribution& source, const FeatureDistribution& other) {
  const double lo = std::min(source.lo, other.lo), hi = std::max(source.hi, other.hi);
  const TransferOptions o;
  return KullbackLeibler(Rebin(source, 1.0, lo, hi, o.bins, o.smoothing), Rebin(other, 1.0, lo, hi, o.bins, o.smoothing));
}

std::string DistributionPicture(const SeedResult& r) {
  std::vector<std::string> columns;
  std::vector<const DistributionPanel*> drawn;
  for (const DistributionPanel& p : r.distributions) {
    if (p.drawn) columns.push_back(p.name), drawn.push_back(&p);
  }
  const std::vector<std::string>& features = r.distributions.front().set.names;
  std::vector<std::vector<HistogramCell>> cells(features.size());
  for (size_t f = 0; f < features.size(); ++f) {
    for (const DistributionPanel* p : drawn) {
      const FeatureDistribution& d = p->set.features[f];
      cells[f].push_back({Rebin(d, 1.0, d.lo, d.hi, 30, 0.0), d.lo, d.hi});
    }
  }
  return HistogramGrid(r.description.name + ": recognition-view features (seed " + std::to_string(r.seed) + ")",
                       columns, features, cells);
}

using Distance = double (*)(const FeatureDistribution&, const FeatureDistribution&);

// Distance of panel `panel` to the boid source (panel 0) for one feature, or averaged over all
// features when `feature` is the feature count.
double PanelDistance(const SeedResult& r, size_t panel, size_t feature, Distance distance) {
  const std::vector<FeatureDistribution>& source = r.distributions.front().set.features;
  const std::vector<FeatureDistribution>& other = r.distributions[panel].set.features;
  if (feature < source.size()) return distance(source[feature], other[feature]);
  double sum = 0.0;
  for (size_t f = 0; f < source.size(); ++f) sum += distance(source[f], other[f]);
  return sum / static_cast<double>(source.size());
}

// Per feature (and their mean): distance of every panel but the source to the source, mean ± sd over seeds.
std::string DistanceTable(const std::vector<const SeedResult*>& seeds, Distance distance) {
  const SeedResult& first = *seeds.front();
  std::vector<std::string> header = {"feature"};
  for (size_t p = 1; p < first.distributions.size(); ++p) header.push_back(first.distributions[p].name);
  MdTable table(header);
  const std::vector<std::string>& features = first.distributions.front().set.names;
  for (size_t f = 0; f <= features.size(); ++f) {
    std::vector<std::string> row = {f < features.size() ? features[f] : "**mean over features**"};
    for (size_t p = 1; p < first.distributions.size(); ++p) {
      Sample s;
      for (const SeedResult* r : seeds) s.Add(PanelDistance(*r, p, f, distance));
      row.push_back(s.Show(3));
    }
    table.Add(row);
  }
  return table.Render();
}

std::string DistributionsSection(const std::vector<std::string>& platforms, const std::vector<SeedResult>& results,
                                 const std::string& figures_link, PaperReport& report) {
  std::ostringstream md;
  md << "## 1. Feature distributions before and after transfer (Fig. 6–7)\n\n"
     << "The recognition view's eleven features (the knowledge base's input) of: the boid source statistics "
        "mixed class-balanced; the robot rows of all twelve presets untransferred; those rows through the "
        "one-shot libraries (robust and paper mode, same_name, algorithm1); and each iterative library's own "
        "rows (random presets plus its tuned behaviours) before and through the library. Pictures: the first "
        "seed, each cell on its own range (printed under it). Tables: mean ± sd over seeds of the distance "
        "to the boid source; KLD(source ‖ X) on Algorithm 1's 50 common bins over both raw ranges with one "
        "Laplace pseudo-row per bin, and the Kolmogorov–Smirnov distance sup|F_source − F_X| on raw values; "
        "0 means identical.\n\n"
     << "**Paper:** Fig. 7 shows histograms only and gives no distances; it reports that one-shot and "
        "iterative transfer both match the source's distributions and ranges, the iterative covering more of "
        "the boid range. (Its Fig. 6, Zhong et al.'s original transfer, is not reimplemented.)\n\n";
  for (const std::string& platform : platforms) {
    const std::vector<const SeedResult*> seeds = OfPlatform(results, platform);
    const std::string file = "results-distributions-" + platform + ".svg";
    report.figures.push_back({file, DistributionPicture(*seeds.front())});
    md << "### " << PlatformTitle(platform) << "\n\n" << Link(figures_link, file, platform + " distributions")
       << "KLD(boid source ‖ X):\n\n" << DistanceTable(seeds, DistanceKld)
       << "Kolmogorov–Smirnov distance to the boid source:\n\n" << DistanceTable(seeds, KolmogorovSmirnov);
  }
  return md.str();
}

// ---- 2. recognition ------------------------------------------------------------------------

std::string RecognitionSection(const std::vector<std::string>& platforms, const std::vector<SeedResult>& results) {
  std::ostringstream md;
  md << "## 2. Recognition of transferred robot data (Table 3)\n\n"
     << "Every library (and no library) feeds the knowledge base fresh recordings of all twelve presets — "
        "another random stream of the same seed, never seen by any library — labelled Table 2 = 1 "
        "(collective), Table 1 = 0 (random). Per row: each robot-tick row's verdict against its preset's "
        "label. Per behaviour: a preset counts as recognised collective when at least half its rows are "
        "(precision is 0 when nothing is called collective). One-shot libraries: configuration transfer "
        "does not touch the feature mapping, so algorithm1 and bounds recognise identically and appear once. "
        "Iterative libraries: the configuration transfer decides which tuned behaviours were added, so both "
        "appear. The paper's column repeats its Table 3 row for the extraction (it reports one configuration "
        "per extraction, and does not say whether per row or per behaviour).\n\n";
  for (const std::string& platform : platforms) {
    const std::vector<const SeedResult*> seeds = OfPlatform(results, platform);
    const PaperRecognition paper = PaperTable3(platform);
    MdTable table({"extraction", "mode", "selection", "view", "configuration", "row accuracy", "row precision",
                   "row recall", "behaviour accuracy", "behaviour precision", "behaviour recall",
                   "paper (Table 3): accuracy, precision, recall"});
    for (size_t m = 0; m < seeds.front()->recognition.size(); ++m) {
      const Method& method = seeds.front()->recognition[m].method;
      Sample ra, rp, rr, ba, bp, br;
      for (const SeedResult* r : seeds) {
        const RecognitionScores& s = r->recognition[m].scores;
        ra.Add(s.row_accuracy), rp.Add(s.row_precision), rr.Add(s.row_recall);
        ba.Add(s.behaviour_accuracy), bp.Add(s.behaviour_precision), br.Add(s.behaviour_recall);
      }
      const bool none = method.extraction == Extraction::kNone;
      const LibraryOptions& o = method.options;
      table.Add({ExtractionName(method.extraction), none ? "—" : std::string(ModeName(o.transfer.mode)),
                 none ? "—" : std::string(SelectionName(o.transfer.selection)), none ? "—" : std::string(ViewName(o.view)),
                 method.extraction == Extraction::kIterative ? std::string(ConfigurationTransferName(o.configuration)) : "—",
                 ra.Show(1, 100) + " %", rp.Show(2), rr.Show(2), ba.Show(1, 100) + " %", bp.Show(2), br.Show(2),
                 none ? "—" : method.extraction == Extraction::kOneShot ? paper.one_shot : paper.iterative});
    }
    md << "### " << PlatformTitle(platform) << "\n\n" << table.Render();

    // Which presets the default-option methods get right.
    const std::vector<Preset>& presets = seeds.front()->presets;
    std::vector<size_t> shown;
    std::vector<std::string> header = {"preset", "label"};
    for (size_t m = 0; m < seeds.front()->recognition.size(); ++m) {
      const Method& method = seeds.front()->recognition[m].method;
      const LibraryOptions& o = method.options;
      const LibraryOptions d = PaperDefaultOptions();
      if (method.extraction == Extraction::kNone ||
          (o.transfer.selection == d.transfer.selection && o.view == d.view && o.configuration == d.configuration)) {
        shown.push_back(m);
        header.push_back(method.extraction == Extraction::kNone ? "no transfer"
                                                                : ExtractionName(method.extraction) + " " +
                                                                      std::string(ModeName(o.transfer.mode)));
      }
    }
    header.push_back("polarisation (no library)");
    header.push_back("collective windows (ground truth)");
    MdTable per_preset(header);
    for (size_t b = 0; b < presets.size(); ++b) {
      std::vector<std::string> row = {presets[b].name, presets[b].intent == "collective" ? "1" : "0"};
      for (size_t m : shown) {
        Sample s;
        for (const SeedResult* r : seeds) s.Add(r->recognition[m].scores.behaviour_fractions[b]);
        row.push_back(s.Show(0, 100) + " %");
      }
      Sample polarisation;
      for (const SeedResult* r : seeds) polarisation.Add(r->fresh_polarisation[b]);
      row.push_back(polarisation.Show(2));
      Sample truth;
      for (const SeedResult* r : seeds) truth.Add(r->fresh_ground_truth[b]);
      row.push_back(truth.Show(0, 100) + " %");
      per_preset.Add(row);
    }
    md << "Share of each fresh preset's rows the knowledge base calls structured (same_name, recognition view, "
          "algorithm1; mean ± sd over seeds), the recording's polarisation, which needs no library (1 = all "
          "robots head the same way, " << (platform == "pioneer" ? "0.32" : "0.52")
       << " for independent uniform headings), and the share of its windows the ground truth calls collective "
          "(after its 10 s transient): how distinct the labels are in our simulation.\n\n"
       << per_preset.Render();
  }
  return md.str();
}

// ---- 3. tuning -----------------------------------------------------------------------------

// Which judge a reward table uses: a library (the method's own, or the common reference), or a
// measure that needs none — polarisation, and the ground truth's share of collective windows.
enum class Judge { kOwn, kReference, kPolarisation, kGroundTruth };

bool NeedsNoLibrary(Judge judge) { return judge == Judge::kPolarisation || judge == Judge::kGroundTruth; }
int Decimals(Judge judge) { return NeedsNoLibrary(judge) ? 2 : 0; }

// A tuned method's run, or the untuned preset's (method −1).
const BehaviourRun& RunOf(const PresetTuning& pt, int method) { return method < 0 ? pt.untuned : pt.tuned[method]; }

double Value(const BehaviourRun& b, Judge judge) {
  switch (judge) {
    case Judge::kOwn: return b.own_reward;
    case Judge::kReference: return b.judge_reward;
    case Judge::kPolarisation: return b.polarisation;
    case Judge::kGroundTruth: break;
  }
  return b.ground_truth_share;
}

struct TuningCells {
  std::vector<std::string> columns;
  std::vector<std::vector<Sample>> cells;  // [preset + mean row][column]
  std::vector<std::string> presets;
};

// Rows: presets then their mean (over presets × seeds); columns: the untuned preset (except for the
// own-judge table) then every tuned method.
TuningCells CollectTuning(const PaperSpec& spec, const std::vector<const SeedResult*>& seeds, Judge judge) {
  std::vector<int> methods;  // −1: the untuned preset, which has no library of its own to judge it
  if (judge != Judge::kOwn) methods.push_back(-1);
  for (size_t m = 0; m < spec.tuned.size(); ++m) methods.push_back(static_cast<int>(m));
  TuningCells t;
  for (int m : methods) t.columns.push_back(m < 0 ? "untuned preset" : TunedLabel(spec.tuned[m]));
  const size_t presets = seeds.front()->tuning.size();
  t.cells.assign(presets + 1, std::vector<Sample>(methods.size()));
  for (size_t p = 0; p < presets; ++p) {
    t.presets.push_back(seeds.front()->tuning[p].preset);
    for (const SeedResult* r : seeds) {
      for (size_t c = 0; c < methods.size(); ++c) {
        const double v = Value(RunOf(r->tuning[p], methods[c]), judge);
        t.cells[p][c].Add(v);
        t.cells[presets][c].Add(v);
      }
    }
  }
  return t;
}

std::string TuningTable(const PaperSpec& spec, const std::vector<const SeedResult*>& seeds, Judge judge,
                        const std::string& platform) {
  const TuningCells t = CollectTuning(spec, seeds, judge);
  const int decimals = Decimals(judge);
  std::vector<std::string> header = {"preset"};
  header.insert(header.end(), t.columns.begin(), t.columns.end());
  MdTable table(header);
  for (size_t p = 0; p <= t.presets.size(); ++p) {
    std::vector<std::string> row = {p < t.presets.size() ? t.presets[p] : "**mean over presets × seeds**"};
    for (const Sample& s : t.cells[p]) row.push_back(s.Show(decimals));
    table.Add(row);
  }
  if (judge == Judge::kOwn) {
    std::vector<std::string> untuned = {"untuned preset, same judge (mean)"};
    for (size_t m = 0; m < spec.tuned.size(); ++m) {
      Sample s;
      for (const SeedResult* r : seeds) {
        for (const PresetTuning& pt : r->tuning) s.Add(pt.untuned_own_rewards[m]);
      }
      untuned.push_back(s.Show(0));
    }
    table.Add(untuned);
  }
  if (!NeedsNoLibrary(judge)) {
    std::vector<std::string> paper = {"paper (Fig. " + std::string(platform == "pioneer" ? "8" : "9") + ", mean of 6)"};
    if (judge != Judge::kOwn) paper.push_back("—");
    for (const Method& m : spec.tuned) paper.push_back(PaperTunedReward(platform, m.extraction));
    table.Add(paper);
  }
  return table.Render();
}

std::string TuningChart(const PaperSpec& spec, const std::vector<const SeedResult*>& seeds, Judge judge,
                        const std::string& title) {
  const TuningCells t = CollectTuning(spec, seeds, judge);
  std::vector<BarSeries> series;
  for (size_t c = 0; c < t.columns.size(); ++c) {
    BarSeries s{t.columns[c], kPalette[c % kPalette.size()], {}, {}};
    for (size_t p = 0; p < t.presets.size(); ++p) {
      s.values.push_back(t.cells[p][c].Mean());
      s.errors.push_back(t.cells[p][c].Sd());
    }
    series.push_back(std::move(s));
  }
  const double bound = 5.0 * spec.windows;
  return GroupedBarChart(title, "cumulative reward of " + std::to_string(spec.windows) + " windows", t.presets, series,
                         -bound, bound);
}

std::string StepsTable(const PaperSpec& spec, const std::vector<const SeedResult*>& seeds) {
  MdTable table({"method", "CoMoT steps (mean)", "tuning wall time p50", "p99", "paper"});
  for (size_t m = 0; m < spec.tuned.size(); ++m) {
    Sample steps;
    std::vector<double> seconds;
    for (const SeedResult* r : seeds) {
      for (const PresetTuning& pt : r->tuning) {
        steps.Add(pt.tuned[m].steps);
        seconds.push_back(pt.tuned[m].tune_seconds);
      }
    }
    table.Add({TunedLabel(spec.tuned[m]), Fixed(steps.Mean(), 1), Fixed(1e3 * Quantile(seconds, 0.5), 1) + " ms",
               Fixed(1e3 * Quantile(seconds, 0.99), 1) + " ms", "< 10 steps, < 10 s"});
  }
  return table.Render();
}

// Mean tuned robot configuration per method: where B2R sent CoMoT's choice.
std::string TunedConfigurationTable(const PaperSpec& spec, const std::vector<const SeedResult*>& seeds) {
  const std::vector<Param> shown = {Param::kWs, Param::kWa, Param::kWc, Param::kVmax, Param::kRs, Param::kRc, Param::kRa};
  std::vector<std::string> header = {"behaviours"};
  for (Param p : shown) header.push_back(std::string(kParamNames[static_cast<int>(p)]) + " mean [min, max]");
  MdTable table(header);
  const auto add = [&](const std::string& name, const std::function<const BehaviourRun&(const PresetTuning&)>& pick) {
    std::vector<std::string> row = {name};
    for (Param p : shown) {
      Sample s;
      for (const SeedResult* r : seeds) {
        for (const PresetTuning& pt : r->tuning) s.Add(pick(pt).robot_params[p]);
      }
      row.push_back(Fixed(s.Mean(), 3) + " [" + Fixed(s.Min(), 3) + ", " + Fixed(s.Max(), 3) + "]");
    }
    table.Add(row);
  };
  add("untuned random presets", [](const PresetTuning& pt) -> const BehaviourRun& { return pt.untuned; });
  for (size_t m = 0; m < spec.tuned.size(); ++m) {
    add("tuned, " + TunedLabel(spec.tuned[m]), [m](const PresetTuning& pt) -> const BehaviourRun& { return pt.tuned[m]; });
  }
  return table.Render();
}

// Fig. 4's loop step by step for each grown library that is also tuned with.
std::string GrowthTables(const PaperSpec& spec, const std::vector<const SeedResult*>& seeds) {
  std::ostringstream md;
  for (const Method& m : spec.tuned) {
    if (m.extraction != Extraction::kIterative) continue;
    size_t g = 0;
    while (g < seeds.front()->growth.size() && OptionsLabel(seeds.front()->growth[g].options) != OptionsLabel(m.options)) ++g;
    if (g == seeds.front()->growth.size()) continue;
    MdTable table({"iteration", "tuned from", "boid Wa chosen by CoMoT", "robot Wa after B2R",
                   "structured share, own library (before adding)", "structured share, reference judge",
                   "polarisation", "collective windows (ground truth)"});
    int balanced = 0;
    for (const SeedResult* r : seeds) balanced += r->growth[g].balanced;
    for (size_t i = 0; i < seeds.front()->growth[g].steps.size(); ++i) {
      Sample boid_wa, robot_wa, own, judge, pol, truth;
      for (const SeedResult* r : seeds) {
        if (i >= r->growth[g].steps.size()) continue;
        const GrowthStep& s = r->growth[g].steps[i];
        boid_wa.Add(s.boid_wa), robot_wa.Add(s.robot_wa), own.Add(s.own_fraction), judge.Add(s.judge_fraction),
            pol.Add(s.polarisation), truth.Add(s.ground_truth_share);
      }
      table.Add({std::to_string(i + 1), seeds.front()->growth[g].steps[i].tuned_from, boid_wa.Show(3), robot_wa.Show(4),
                 own.Show(2), judge.Show(2), pol.Show(2), truth.Show(0, 100) + " %"});
    }
    md << "Growth of the " << TunedLabel(m) << " library (balanced on " << balanced << " of " << seeds.size()
       << " seeds; mean ± sd over seeds):\n\n" << table.Render();
  }
  return md.str();
}

// Per seed the mean over presets of a method's values (−1: the untuned presets); their spread is
// what another set of seeds would change.
Sample SeedMeans(const std::vector<const SeedResult*>& seeds, int method, Judge judge) {
  Sample means;
  for (const SeedResult* r : seeds) {
    Sample s;
    for (const PresetTuning& pt : r->tuning) s.Add(Value(RunOf(pt, method), judge));
    means.Add(s.Mean());
  }
  return means;
}

// The default-option methods ordered: what the paper's claim is about.
std::string MeasuredOrdering(const PaperSpec& spec, const std::vector<const SeedResult*>& seeds, Judge judge) {
  std::vector<std::pair<std::string, Sample>> items;
  for (Extraction e : {Extraction::kNone, Extraction::kOneShot, Extraction::kIterative}) {
    const int m = IndexOf(spec.tuned, DefaultMethod(e));
    if (m >= 0) items.push_back({ExtractionName(e), SeedMeans(seeds, m, judge)});
  }
  if (judge != Judge::kOwn) items.push_back({"untuned", SeedMeans(seeds, -1, judge)});
  return Ordering(items, Decimals(judge));
}

// Whether iterative ≥ one-shot ≥ no transfer holds for the default methods' mean rewards.
bool PaperOrderingHolds(const PaperSpec& spec, const std::vector<const SeedResult*>& seeds, Judge judge) {
  std::vector<double> means;
  for (Extraction e : {Extraction::kIterative, Extraction::kOneShot, Extraction::kNone}) {
    const int m = IndexOf(spec.tuned, DefaultMethod(e));
    if (m < 0) return false;
    means.push_back(SeedMeans(seeds, m, judge).Mean());
  }
  return means[0] >= means[1] && means[1] >= means[2];
}

std::string RandomPresetWaRange(const std::vector<Preset>& presets, const std::string& intent) {
  Sample wa;
  for (const Preset& p : presets) {
    if (p.intent == intent) wa.Add(p.params[Param::kWa]);
  }
  return "[" + Fixed(wa.Min(), 2) + ", " + Fixed(wa.Max(), 2) + "]";
}

// A parameter over a method's tuned behaviours (−1: the untuned presets), all presets and seeds.
Sample TunedParam(const std::vector<const SeedResult*>& seeds, int method, Param p) {
  Sample s;
  for (const SeedResult* r : seeds) {
    for (const PresetTuning& pt : r->tuning) s.Add(RunOf(pt, method).robot_params[p]);
  }
  return s;
}

std::string Range(const Sample& s, int decimals) { return "[" + Fixed(s.Min(), decimals) + ", " + Fixed(s.Max(), decimals) + "]"; }

// What the iterative loop added and why it does (not) beat the one-shot library on this platform:
// the tuned alignment weight before and after B2R against the range of the robot data's Wa.
std::string Investigation(const PaperSpec& spec, const std::vector<const SeedResult*>& seeds) {
  const int none = IndexOf(spec.tuned, DefaultMethod(Extraction::kNone));
  const int one_shot = IndexOf(spec.tuned, DefaultMethod(Extraction::kOneShot));
  const int iterative = IndexOf(spec.tuned, DefaultMethod(Extraction::kIterative));
  if (one_shot < 0 || iterative < 0) return "";
  const PlatformDescription& d = seeds.front()->description;
  Sample random_wa, collective_wa, boid_wa, robot_wa, own, judge, polarisation, truth;
  for (const Preset& p : seeds.front()->presets) (p.intent == "collective" ? collective_wa : random_wa).Add(p.params[Param::kWa]);
  for (const SeedResult* r : seeds) {
    for (const GrowthRecord& g : r->growth) {
      if (OptionsLabel(g.options) != OptionsLabel(PaperDefaultOptions())) continue;
      for (const GrowthStep& step : g.steps) {
        boid_wa.Add(step.boid_wa), robot_wa.Add(step.robot_wa), own.Add(step.own_fraction);
        judge.Add(step.judge_fraction), polarisation.Add(step.polarisation), truth.Add(step.ground_truth_share);
      }
    }
  }
  const auto reward = [&](int m) { return SeedMeans(seeds, m, Judge::kReference).Show(0); };
  const auto wa = [&](int m) { return Fixed(TunedParam(seeds, m, Param::kWa).Mean(), 3); };
  std::ostringstream md;
  md << "**Iterative vs one-shot: what the loop added.** The random presets' Wa lie in " << Range(random_wa, 2)
     << ", the collective presets' in " << Range(collective_wa, 2) << ". Growing the iterative robust algorithm1 "
     << "library, CoMoT chose boid Wa in " << Range(boid_wa, 3) << "; after B2R the added behaviours had robot Wa in "
     << Range(robot_wa, 4) << ". Labelled collective, they had on average " << Fixed(own.Mean(), 2)
     << " of their rows structured through the library they were tuned with (" << Fixed(judge.Mean(), 2)
     << " through the reference judge) and polarisation " << Fixed(polarisation.Mean(), 2) << " (independent headings: "
     << (d.agent_count >= 8 ? "0.32" : "0.52") << "); the ground truth called " << Fixed(100 * truth.Mean(), 0)
     << " % of their windows collective. ";
  std::string fixed;  // parameters every random preset shares: B2R of a constant returns the constant
  for (int p = 0; p < kParamCount; ++p) {
    Sample values;
    for (const Preset& preset : PresetsOf(seeds.front()->presets, d.name, "random")) values.Add(preset.params.values[p]);
    if (values.Max() == values.Min()) fixed += (fixed.empty() ? "" : ", ") + std::string(kParamNames[p]);
  }
  const bool trapped = robot_wa.Max() <= random_wa.Max() + 1e-9 && random_wa.Max() < collective_wa.Min();
  if (trapped) {
    md << "B2R maps a configuration through the robot data's own statistics and, in robust mode, clamps it to the "
          "data's range (paper mode scales by the ratio of the means; see its growth table), so with random "
          "presets only **every tuned Wa came back inside the random presets' range**, below every collective "
          "preset's. The added behaviours move "
          "like random ones, the rebuilt library's Wa statistics hardly change, and the next iteration maps the same "
          "way: a fixed point. The final iterative library tunes Wa to " << wa(iterative) << " (one-shot: "
       << wa(one_shot) << ", because its data include the collective presets) and its behaviours score "
       << reward(iterative) << " with the common judge against one-shot's " << reward(one_shot) << ".";
  } else {
    md << "The random presets already reach Wa " << Fixed(random_wa.Max(), 2) << ", so B2R can return high "
          "alignment weights and there is no fixed point in Wa on this platform: the iterative library tunes much "
          "like the one-shot one (tuned Wa " << wa(iterative) << " against " << wa(one_shot) << "; common judge "
       << reward(iterative) << " against " << reward(one_shot) << ").";
  }
  if (!fixed.empty()) {
    md << " The random presets share one value of " << fixed << ": with random data only, these have zero "
          "spread in the robot data, so robust B2R (which scales by that spread) returns that value whatever "
          "CoMoT chooses, in every iteration; paper-mode B2R multiplies by the ratio of the means instead, "
          "unclamped.";
  }
  const int bounds = IndexOf(spec.tuned, Method{Extraction::kIterative, [] {
                               LibraryOptions o;
                               o.configuration = ConfigurationTransfer::kBounds;
                               return o;
                             }()});
  if (bounds >= 0) {
    md << " Configuration transfer `bounds` does not depend on the library's data, so all its columns (one-shot "
          "and iterative, robust and paper) tune identical behaviours — only their judges differ: Wa "
       << wa(bounds) << ", but Rs " << Fixed(TunedParam(seeds, bounds, Param::kRs).Mean(), 2) << ", Ra "
       << Fixed(TunedParam(seeds, bounds, Param::kRa).Mean(), 2) << " " << d.UnitOf(Param::kRa) << " and Vmax "
       << Fixed(TunedParam(seeds, bounds, Param::kVmax).Mean(), 2) << " " << d.UnitOf(Param::kVmax)
       << ", linear between bounds that do not share the platforms' scales; common judge " << reward(bounds) << ".";
  }
  if (none >= 0) {
    md << " Without a library the tuned boid values are clamped into the robot's bounds and read in robot units "
          "(Rs " << Fixed(TunedParam(seeds, none, Param::kRs).Mean(), 2) << ", Rc "
       << Fixed(TunedParam(seeds, none, Param::kRc).Mean(), 2) << ", Ra " << Fixed(TunedParam(seeds, none, Param::kRa).Mean(), 2)
       << " " << d.UnitOf(Param::kRa) << ", Vmax " << Fixed(TunedParam(seeds, none, Param::kVmax).Mean(), 2) << " "
       << d.UnitOf(Param::kVmax) << "); common judge " << reward(none) << ", polarisation "
       << SeedMeans(seeds, none, Judge::kPolarisation).Show(2) << ", collective windows by the ground truth "
       << SeedMeans(seeds, none, Judge::kGroundTruth).Show(2) << ".";
  }
  return md.str() + "\n\n";
}

std::string TuningSection(const PaperSpec& spec, const std::vector<std::string>& platforms,
                          const std::vector<SeedResult>& results, const std::string& figures_link, PaperReport& report) {
  std::ostringstream md;
  md << "## 3. Tuning the random presets (Fig. 8–9)\n\n"
     << "Each random preset (PR1–6, SR1–6) is tuned offline by CoMoT in boid space (Fig. 5: R2B, at most 10 "
        "ten-tick windows on a 200-boid swarm, B2R) through each method — no library (robot values clamped "
        "into the boid bounds and back), the one-shot and the iterative libraries (same_name selection, "
        "recognition view; mode and configuration transfer as named) — and the tuned configuration runs on the "
        "platform for " << spec.windows << " ten-tick windows from the same placement as every other method's. "
        "The cumulative reward Σ 5(2f − 1) lies in [−" << 5 * spec.windows << ", " << 5 * spec.windows
     << "]; [250, 500] reads as likely collective.\n\n"
     << "**Which judge.** A library judges robot rows through its own R2B mapping, so rewards judged by "
        "different libraries are not comparable: a library can make its own tuned behaviours look collective. "
        "Table A is each method judged by itself (the paper's protocol: the reward CoMoT sees). Table B judges "
        "every behaviour — untuned and tuned by every method — by one **common reference judge**: the one-shot "
        "robust same_name recognition-view library built from recordings of an independent seed ("
     << spec.judge_seed << "). Because that judge is itself a one-shot robust library it may favour behaviours "
        "that look like its training presets; Table C therefore adds a measure that needs no library at all, the "
        "swarm's polarisation |Σ v_i/|v_i|| / N averaged over the episode (1 = all robots head the same way; "
        "independent uniform headings give 0.32 for 8 Pioneers and 0.52 for 3 BOLTs). Mean ± sd over seeds; the mean "
        "row is over presets × seeds.\n\n";
  for (const std::string& platform : platforms) {
    const std::vector<const SeedResult*> seeds = OfPlatform(results, platform);
    const std::string own_file = "results-tuning-own-" + platform + ".svg";
    const std::string judge_file = "results-tuning-judge-" + platform + ".svg";
    report.figures.push_back({own_file, TuningChart(spec, seeds, Judge::kOwn, platform + ": tuned behaviours, each judged by its own library")});
    report.figures.push_back({judge_file, TuningChart(spec, seeds, Judge::kReference, platform + ": judged by the common reference library")});
    md << "### " << PlatformTitle(platform) << "\n\n"
       << "**Measured ordering** (default methods; mean ± sd over seeds of each seed's mean over presets; ≈ where "
          "neighbours differ by less than their spread) — own judge: "
       << MeasuredOrdering(spec, seeds, Judge::kOwn) << "; common judge: " << MeasuredOrdering(spec, seeds, Judge::kReference)
       << "; polarisation: " << MeasuredOrdering(spec, seeds, Judge::kPolarisation)
       << "; **ground truth** (share of collective windows): " << MeasuredOrdering(spec, seeds, Judge::kGroundTruth)
       << ". Paper: iterative ≥ one-shot ≥ no transfer.\n\n"
       << "A. Reward of the tuned behaviour, judged by the library it was tuned with (not comparable across "
          "columns):\n\n" << TuningTable(spec, seeds, Judge::kOwn, platform) << Link(figures_link, own_file, "own judge")
       << "B. Reward judged by the common reference library (comparable across columns):\n\n"
       << TuningTable(spec, seeds, Judge::kReference, platform) << Link(figures_link, judge_file, "common judge")
       << "C. Polarisation of the episode (no library involved; the paper has no such measure):\n\n"
       << TuningTable(spec, seeds, Judge::kPolarisation, platform)
       << "D. Share of the episode's windows the ground truth calls collective (no library; a behaviour is "
          "collective at 0.50 or more):\n\n"
       << TuningTable(spec, seeds, Judge::kGroundTruth, platform)
       << "CoMoT steps and wall time per tuning (boid-space simulation included):\n\n" << StepsTable(spec, seeds)
       << "Where the tuned configurations landed (robot units; the random presets' Wa lie in "
       << RandomPresetWaRange(seeds.front()->presets, "random") << ", the collective presets' in "
       << RandomPresetWaRange(seeds.front()->presets, "collective") << "):\n\n"
       << TunedConfigurationTable(spec, seeds) << GrowthTables(spec, seeds) << Investigation(spec, seeds);
  }
  return md.str();
}

// ---- 4. coverage ---------------------------------------------------------------------------

std::vector<int> CoveredColumns(const PaperSpec& spec) {
  std::vector<int> columns;
  for (size_t m = 0; m < spec.tuned.size(); ++m) {
    if (std::find(spec.covered.begin(), spec.covered.end(), spec.tuned[m]) != spec.covered.end()) {
      columns.push_back(static_cast<int>(m));
    }
  }
  return columns;
}

std::string CoverageChart(const PaperSpec& spec, const std::vector<const SeedResult*>& seeds, const std::string& title) {
  std::vector<int> columns = {-1};
  for (int m : CoveredColumns(spec)) columns.push_back(m);
  std::vector<Series> series;
  for (size_t c = 0; c < columns.size(); ++c) {
    Series s{columns[c] < 0 ? "untuned presets" : TunedLabel(spec.tuned[columns[c]]), kPalette[c % kPalette.size()], {}, {}};
    const CoverageCurve& shape = RunOf(seeds.front()->tuning.front(), columns[c]).coverage;
    const size_t frames = shape.percent.size(), stride = std::max<size_t>(1, frames / 300);
    for (size_t f = 0; f < frames; f += stride) {
      Sample mean;
      for (const SeedResult* r : seeds) {
        for (const PresetTuning& pt : r->tuning) mean.Add(RunOf(pt, columns[c]).coverage.percent[f]);
      }
      s.x.push_back(shape.seconds[f]);
      s.y.push_back(mean.Mean());
    }
    series.push_back(std::move(s));
  }
  return LineChart(title, "seconds", "covered cells of the 10 x 10 grid (%)", series);
}

std::string CoverageSection(const PaperSpec& spec, const std::vector<std::string>& platforms,
                            const std::vector<SeedResult>& results, const std::string& figures_link, PaperReport& report) {
  std::ostringstream md;
  md << "## 4. Coverage (Table 4, Fig. 12)\n\n"
     << "The untuned random presets and the behaviours tuned by the methods below run for the coverage time ("
     << Fixed(spec.pioneer_coverage_seconds, 0) << " s on the Pioneer, " << Fixed(spec.sphero_coverage_seconds, 0)
     << " s on the BOLTs) from the same placements; a cell of the 10 × 10 grid is covered once any robot visits "
        "it. Coverage % at the end and the time (min) the maximum was first reached, mean ± sd over seeds. The "
        "paper's Table 4 lists its iteratively tuned behaviours.\n\n";
  const std::vector<int> covered = CoveredColumns(spec);
  for (const std::string& platform : platforms) {
    const std::vector<const SeedResult*> seeds = OfPlatform(results, platform);
    std::vector<int> columns = {-1};
    columns.insert(columns.end(), covered.begin(), covered.end());
    std::vector<std::string> header = {"preset"};
    for (int c : columns) {
      const std::string name = c < 0 ? "untuned" : TunedLabel(spec.tuned[c]);
      header.push_back(name + ": coverage");
      header.push_back(name + ": min to max");
    }
    header.push_back("paper (iterative): coverage");
    header.push_back("paper: min");
    MdTable table(header);
    const size_t presets = seeds.front()->tuning.size();
    std::vector<Sample> mean_percent(columns.size()), mean_minutes(columns.size());
    Sample paper_percent, paper_minutes;
    for (size_t p = 0; p < presets; ++p) {
      const std::string& preset = seeds.front()->tuning[p].preset;
      std::vector<std::string> row = {preset};
      for (size_t c = 0; c < columns.size(); ++c) {
        Sample percent, minutes;
        for (const SeedResult* r : seeds) {
          const CoverageCurve& curve = RunOf(r->tuning[p], columns[c]).coverage;
          for (Sample* s : {&percent, &mean_percent[c]}) s->Add(curve.max_percent);
          for (Sample* s : {&minutes, &mean_minutes[c]}) s->Add(curve.seconds_to_max / 60.0);
        }
        row.push_back(percent.Show(0) + " %");
        row.push_back(minutes.Show(2));
      }
      const auto [percent, minutes] = PaperCoverage(preset).value_or(std::pair<double, double>{0, 0});
      paper_percent.Add(percent), paper_minutes.Add(minutes);
      row.push_back(Fixed(percent, 0) + " %");
      row.push_back(Fixed(minutes, 2));
      table.Add(row);
    }
    std::vector<std::string> mean_row = {"**mean**"};
    for (size_t c = 0; c < columns.size(); ++c) {
      mean_row.push_back(mean_percent[c].Show(0) + " %");
      mean_row.push_back(mean_minutes[c].Show(2));
    }
    mean_row.push_back(paper_percent.Show(0) + " %");
    mean_row.push_back(paper_minutes.Show(2));
    table.Add(mean_row);
    const std::string file = "results-coverage-" + platform + ".svg";
    report.figures.push_back({file, CoverageChart(spec, seeds, platform + ": mean coverage over presets and seeds")});
    md << "### " << PlatformTitle(platform) << "\n\n" << table.Render() << Link(figures_link, file, platform + " coverage");
  }
  return md.str();
}

// ---- 5. timings ----------------------------------------------------------------------------

std::string TimingsSection(const std::vector<std::string>& platforms, const std::vector<SeedResult>& results,
                           int threads) {
  MdTable table({"platform", "library builds", "robot rows (one-shot)", "build p50", "build p99", "tunings",
                 "tuning p50", "tuning p99", "paper"});
  for (const std::string& platform : platforms) {
    std::vector<double> builds, tunes;
    int64_t rows = 0;
    for (const SeedResult* r : OfPlatform(results, platform)) {
      builds.insert(builds.end(), r->build_seconds.begin(), r->build_seconds.end());
      tunes.insert(tunes.end(), r->tune_seconds.begin(), r->tune_seconds.end());
      rows = r->one_shot_robot_rows;
    }
    table.Add({platform, std::to_string(builds.size()), std::to_string(rows), Fixed(1e3 * Quantile(builds, 0.5), 2) + " ms",
               Fixed(1e3 * Quantile(builds, 0.99), 2) + " ms", std::to_string(tunes.size()),
               Fixed(1e3 * Quantile(tunes, 0.5), 1) + " ms", Fixed(1e3 * Quantile(tunes, 0.99), 1) + " ms",
               "Algorithm 1 ≈ 10 min; tuning < 10 s; transfer of a new sample ≤ 10 s"});
  }
  std::ostringstream md;
  md << "## 5. Timings\n\n"
     << "Wall-clock times from this run (" << threads << " worker thread(s) sharing the machine, so they vary "
        "from run to run; everything else in this report is deterministic for the seeds). A library build is "
        "Algorithm 1 in both directions, configurations and features, on the robot rows against the "
        "precomputed boid source statistics (one-shot builds and every version of every iterative library); a "
        "tuning is Fig. 5 offline in boid space, simulation included (every tuning of §3 and of the iterative "
        "growth).\n\n"
     << table.Render()
     << "The 4 M-row boid-side build, the transfer throughput and the per-row latency come from "
        "`build/bench/transfer_bench` (`make bench`): its latest figures are in the README's \"Measured figures\" "
        "(\"Transfer\").\n\n";
  return md.str();
}

// ---- summary and configuration ---------------------------------------------------------------

std::string Summary(const PaperSpec& spec, const std::vector<std::string>& platforms,
                    const std::vector<SeedResult>& results) {
  std::ostringstream md;
  md << "## Summary\n\n";
  for (const std::string& platform : platforms) {
    const std::vector<const SeedResult*> seeds = OfPlatform(results, platform);
    const auto verdict = [&](Judge judge) { return PaperOrderingHolds(spec, seeds, judge) ? "holds" : "**does not hold**"; };
    md << "- **" << PlatformTitle(platform) << "**: the paper's ordering iterative ≥ one-shot ≥ no transfer "
       << verdict(Judge::kReference) << " for the tuned behaviours judged by the common reference library, and "
       << verdict(Judge::kOwn) << " when each library judges its own. Common judge (mean reward, ± sd over seeds): "
       << MeasuredOrdering(spec, seeds, Judge::kReference) << "; own judges: " << MeasuredOrdering(spec, seeds, Judge::kOwn)
       << "; polarisation (no library): " << MeasuredOrdering(spec, seeds, Judge::kPolarisation)
       << "; ground truth (share of collective windows, no library): " << MeasuredOrdering(spec, seeds, Judge::kGroundTruth)
       << " — the ordering " << verdict(Judge::kGroundTruth) << " by it. Paper: iterative "
       << PaperTunedReward(platform, Extraction::kIterative) << ", one-shot " << PaperTunedReward(platform, Extraction::kOneShot)
       << ", no transfer " << PaperTunedReward(platform, Extraction::kNone) << ".\n";
    std::vector<std::pair<std::string, Sample>> per_row, per_behaviour;
    for (Extraction e : {Extraction::kNone, Extraction::kOneShot, Extraction::kIterative}) {
      Sample row, behaviour;
      for (const SeedResult* r : seeds) {
        for (const RecognitionResult& x : r->recognition) {
          if (x.method == DefaultMethod(e)) row.Add(100 * x.scores.row_accuracy), behaviour.Add(100 * x.scores.behaviour_accuracy);
        }
      }
      if (row.empty()) continue;
      per_row.push_back({ExtractionName(e), row});
      per_behaviour.push_back({ExtractionName(e), behaviour});
    }
    md << "  Recognition of fresh recordings (default robust libraries), accuracy % per row: " << Ordering(per_row, 1)
       << "; per behaviour: " << Ordering(per_behaviour, 1) << ". Paper (Table 3): one-shot "
       << PaperTable3(platform).one_shot << "; iterative " << PaperTable3(platform).iterative << ".\n";
    md << "  Mean Kolmogorov–Smirnov distance of the recognition-view features to the boid source:";
    const SeedResult& first = *seeds.front();
    for (size_t p = 1; p < first.distributions.size(); ++p) {
      if (!first.distributions[p].drawn) continue;
      Sample ks;
      for (const SeedResult* r : seeds) ks.Add(PanelDistance(*r, p, first.distributions[p].set.names.size(), KolmogorovSmirnov));
      md << (p > 1 ? ", " : " ") << first.distributions[p].name << " " << ks.Show(2);
    }
    md << ". Coverage at the end of the coverage run:";
    std::vector<int> columns = {-1};
    for (int m : CoveredColumns(spec)) columns.push_back(m);
    for (size_t c = 0; c < columns.size(); ++c) {
      Sample percent;
      for (const SeedResult* r : seeds) {
        for (const PresetTuning& pt : r->tuning) percent.Add(RunOf(pt, columns[c]).coverage.max_percent);
      }
      md << (c ? ", " : " ") << (columns[c] < 0 ? "untuned" : TunedLabel(spec.tuned[columns[c]])) << " "
         << percent.Show(0) << " %";
    }
    md << " (paper, iterative: 86–100 %).\n";
  }
  md << "\n";
  return md.str();
}

std::string ConfigurationSection(const PaperSpec& spec, const PaperProvenance& p) {
  std::string seeds;
  for (uint64_t s : spec.seeds) seeds += (seeds.empty() ? "" : ", ") + std::to_string(s);
  MdTable table({"item", "value"});
  table.Add({"seeds", seeds + " (robot placements, recordings, growth and tuning swarms; each method sees the same "
                              "placements and boid swarms for the same preset)"});
  table.Add({"recorded per behaviour", Fixed(spec.record_seconds, 0) + " s of platform time (the paper: ≈ 30 s per scenario)"});
  table.Add({"evaluation episode", std::to_string(spec.windows) + " windows of 10 ticks (Pioneer " +
                                       Fixed(spec.windows, 0) + " s, BOLT " + Fixed(spec.windows * 2.5, 0) + " s)"});
  table.Add({"coverage run", "Pioneer " + Fixed(spec.pioneer_coverage_seconds, 0) + " s, BOLT " +
                                 Fixed(spec.sphero_coverage_seconds, 0) + " s"});
  table.Add({"library variants", std::to_string(spec.variants.size()) + " option sets, each built one-shot and grown iteratively per seed"});
  table.Add({"knowledge base", p.knowledge_base});
  table.Add({"policy", p.policy});
  table.Add({"source statistics", p.source_statistics});
  table.Add({"reference judge", "one-shot, robust, same_name, recognition view, algorithm1, from recordings of seed " +
                                    std::to_string(spec.judge_seed)});
  table.Add({"mode", p.quick ? "**quick** (a smoke run: too few seeds and too short for conclusions)" : "full"});
  table.Add({"run time", Fixed(p.wall_seconds / 60.0, 1) + " min wall on " + std::to_string(p.threads) +
                             " worker thread(s), " + Fixed(p.cpu_seconds / 60.0, 1) +
                             " min CPU (the machine may have been shared)"});
  return table.Render();
}

}  // namespace

PaperReport RenderPaperReport(const PaperSpec& spec, const std::vector<SeedResult>& results,
                              const PaperProvenance& provenance, const std::string& figures_link) {
  PaperReport report;
  std::ostringstream md;
  md << "# The paper's experiments, reproduced\n\n"
     << "Abpeikar, Kasmarik & Garratt (2023), §4: Fig. 6–9, Tables 3–4 and Fig. 12 on our Pioneer 3-DX and "
        "Sphero BOLT simulations. Regenerate with `make paper` (`" << provenance.command << "`).\n\n"
     << "**Judged by libraries.** Rewards and recognition here are the paper's measures: a knowledge base "
        "reading robot features through a transfer library — a library judging its own work. Whether tuned "
        "robots actually swarm is measured without any library, by the ground truth, in "
        "[outcomes.md](outcomes.md) (`make outcomes`); read these numbers beside those.\n\n"
     << "**Labels.** Our knowledge base was trained on labels from the built-in rater (local: an agent flocks "
        "with ≥ 3 neighbours within 50 units heading within cos ≥ 0.9 of their mean), not on the paper's "
        "six-month human survey, and CoMoT was trained on that knowledge base's reward. The paper's numbers "
        "stand beside ours for orientation; they come from a different knowledge base, other robots (CoppeliaSim "
        "Pioneers, real BOLTs) and a different CoMoT.\n\n"
     << ConfigurationSection(spec, provenance) << Summary(spec, provenance.platforms, results)
     << DistributionsSection(provenance.platforms, results, figures_link, report)
     << RecognitionSection(provenance.platforms, results)
     << TuningSection(spec, provenance.platforms, results, figures_link, report)
     << CoverageSection(spec, provenance.platforms, results, figures_link, report)
     << TimingsSection(provenance.platforms, results, provenance.threads);
  report.markdown = md.str();
  return report;
}

}  // namespace comot::experiments
