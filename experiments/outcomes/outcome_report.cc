#include "experiments/outcomes/outcome_report.h"

#include <algorithm>
#include <limits>
#include <map>
#include <sstream>

#include "experiments/markdown.h"
#include "experiments/paper_reference.h"

namespace comot::experiments {
namespace {

const PlatformOutcomes* Find(const std::vector<PlatformOutcomes>& platforms, std::string_view key) {
  for (const PlatformOutcomes& p : platforms) {
    if (p.key == key) return &p;
  }
  return nullptr;
}

const MethodOutcome* MethodOf(const SeedOutcome& seed, std::string_view name) {
  for (const MethodOutcome& m : seed.methods) {
    if (m.method.name == name) return &m;
  }
  return nullptr;
}

bool IsPreset(const JudgedRun& run) { return run.start.rfind("uniform", 0) != 0; }

enum class Starts { kAll, kPresets, kUniform };

// Share of `items` that `pass`, among those `counted` (0 when none is).
template <typename T, typename Pass, typename Counted>
double ShareOf(const std::vector<T>& items, Pass pass, Counted counted) {
  double passed = 0, n = 0;
  for (const T& item : items) {
    if (!counted(item)) continue;
    passed += pass(item) ? 1 : 0;
    n += 1;
  }
  return n > 0 ? passed / n : 0.0;
}
template <typename T, typename Pass>
double ShareOf(const std::vector<T>& items, Pass pass) {
  return ShareOf(items, pass, [](const T&) { return true; });
}

// Share of a seed's runs the ground truth calls collective.
double CollectiveShare(const std::vector<JudgedRun>& runs, Starts which) {
  return ShareOf(
      runs, [](const JudgedRun& r) { return r.collective; },
      [which](const JudgedRun& r) { return which == Starts::kAll || IsPreset(r) == (which == Starts::kPresets); });
}

double MeanOf(const std::vector<JudgedRun>& runs, double JudgedRun::*field) {
  double sum = 0;
  for (const JudgedRun& r : runs) sum += r.*field;
  return runs.empty() ? 0.0 : sum / static_cast<double>(runs.size());
}

double MinWa(const std::vector<JudgedRun>& runs) {
  double least = std::numeric_limits<double>::infinity();
  for (const JudgedRun& r : runs) least = std::min(least, r.params[Param::kWa]);
  return least;
}

// A statistic of one method's seeds; empty when the platform or the method was not run.
template <typename F>
Sample OverSeeds(const PlatformOutcomes* platform, std::string_view method, F statistic) {
  Sample sample;
  if (platform == nullptr) return sample;
  for (const SeedOutcome& seed : platform->seeds) {
    if (const MethodOutcome* m = MethodOf(seed, method)) sample.Add(statistic(*m));
  }
  return sample;
}

Sample TunedCollective(const PlatformOutcomes* p, std::string_view method, Starts which = Starts::kAll) {
  return OverSeeds(p, method, [&](const MethodOutcome& m) { return CollectiveShare(m.tuned, which); });
}

// Share of a method's live sessions whose answer swarms in its episode, by the ground truth.
Sample LiveCollective(const PlatformOutcomes* p, std::string_view method) {
  return OverSeeds(p, method,
                   [](const MethodOutcome& m) { return ShareOf(m.live, [](const LiveRun& l) { return l.result.collective; }); });
}

// Median over every live session of the first proposed window the ground truth calls collective,
// and how many sessions never had one.
std::string FirstCollectiveWindow(const PlatformOutcomes& p, std::string_view method) {
  std::vector<int> first;
  int never = 0;
  for (const SeedOutcome& seed : p.seeds) {
    if (const MethodOutcome* m = MethodOf(seed, method)) {
      for (const LiveRun& l : m->live) {
        if (l.windows_to_collective) first.push_back(*l.windows_to_collective);
        else ++never;
      }
    }
  }
  if (first.empty() && never == 0) return "—";
  std::string median = "none";
  if (!first.empty()) {
    std::nth_element(first.begin(), first.begin() + static_cast<std::ptrdiff_t>(first.size() / 2), first.end());
    median = "median " + std::to_string(first[first.size() / 2]);
  }
  return median + ", never in " + std::to_string(never) + " of " + std::to_string(never + static_cast<int>(first.size()));
}

std::string Percent(const Sample& s) { return s.empty() ? "—" : s.Show(0, 100.0) + " %"; }
std::string Ratio(const Sample& s) { return s.empty() ? "—" : s.Show(2); }

struct Target {
  std::string what;
  std::string measured;
  bool met = false;
};

std::string Verdict(bool known, bool met) { return !known ? "not measured" : met ? "**met**" : "**not met**"; }

std::vector<Target> Targets(const std::vector<PlatformOutcomes>& platforms) {
  const PlatformOutcomes* lab = Find(platforms, "pioneer");
  const PlatformOutcomes* spread = Find(platforms, "pioneer-spread");
  const PlatformOutcomes* sphero = Find(platforms, "sphero");
  const std::string d(kDesignMethod);
  std::vector<Target> targets;
  const auto share_target = [&](const PlatformOutcomes* p, const std::string& what, double at_least) {
    const Sample s = TunedCollective(p, d);
    targets.push_back({what, Percent(s), !s.empty() && s.Mean() >= at_least});
  };
  share_target(lab, "tuned random configurations collective, Pioneer lab deployment ≥ 90 %", 0.9);
  share_target(spread, "tuned random configurations collective, Pioneer spread deployment ≥ 60 %", 0.6);
  share_target(sphero, "tuned random configurations collective, Sphero ≥ 90 %", 0.9);
  {
    Sample contact;
    for (const PlatformOutcomes* p : {lab, spread}) {
      const Sample s = OverSeeds(p, d, [](const MethodOutcome& m) { return MeanOf(m.tuned, &JudgedRun::contact_share); });
      if (!s.empty()) contact.Add(s.Max());
    }
    targets.push_back({"Pioneer robot-ticks within 0.55 m of another ≤ 30 % (worst seed of either deployment)",
                       contact.empty() ? "—" : MarkdownFixed(100 * contact.Max(), 0) + " %",
                       !contact.empty() && contact.Max() <= 0.3});
  }
  {
    const Sample wa = OverSeeds(sphero, d, [](const MethodOutcome& m) { return MinWa(m.tuned); });
    targets.push_back({"no tuned Sphero behaviour with Wa < 0.1", wa.empty() ? "—" : "least Wa " + MarkdownFixed(wa.Min(), 3),
                       !wa.empty() && wa.Min() >= 0.1});
  }
  const auto judge = [&](const PlatformOutcomes* p, std::string_view method) {
    return OverSeeds(p, method, [](const MethodOutcome& m) { return m.judge_balanced_accuracy; });
  };
  const Sample sphero_judge = judge(sphero, d), lab_judge = judge(lab, d);
  targets.push_back({"the design's library as a judge, Sphero: window balanced accuracy ≥ 0.85", Ratio(sphero_judge),
                     !sphero_judge.empty() && sphero_judge.Mean() >= 0.85});
  targets.push_back({"the design's library as a judge, Pioneer lab: window balanced accuracy ≥ 0.75", Ratio(lab_judge),
                     !lab_judge.empty() && lab_judge.Mean() >= 0.75});
  for (const PlatformOutcomes* p : {lab, sphero}) {
    if (p == nullptr) continue;
    const Sample v = judge(p, d), o = judge(p, "one-shot, grounded"), n = judge(p, "no library");
    targets.push_back({p->key + ": judge iterative (verified) ≥ one-shot ≥ no library",
                       Ratio(v) + " / " + Ratio(o) + " / " + Ratio(n),
                       !v.empty() && !o.empty() && !n.empty() && v.Mean() >= o.Mean() && o.Mean() >= n.Mean()});
    const Sample tv = TunedCollective(p, d), to = TunedCollective(p, "one-shot, grounded"),
                 tn = TunedCollective(p, "no library");
    const Sample lv = LiveCollective(p, d), lo = LiveCollective(p, "one-shot, grounded"),
                 ln = LiveCollective(p, "no library");
    targets.push_back({p->key + ": live tuning's answer collective, iterative (verified) ≥ one-shot ≥ no library",
                       Percent(lv) + " / " + Percent(lo) + " / " + Percent(ln),
                       !lv.empty() && !lo.empty() && !ln.empty() && lv.Mean() >= lo.Mean() && lo.Mean() >= ln.Mean()});
    targets.push_back({p->key + ": tuned collective iterative (verified) ≥ one-shot ≥ no library",
                       Percent(tv) + " / " + Percent(to) + " / " + Percent(tn),
                       !tv.empty() && !to.empty() && !tn.empty() && tv.Mean() >= to.Mean() && to.Mean() >= tn.Mean()});
  }
  const Sample sphero_recognition =
      OverSeeds(sphero, d, [](const MethodOutcome& m) { return m.recognition_vs_paper; });
  targets.push_back({"recognition per behaviour, Sphero, against the paper's labels ≥ 0.95", Ratio(sphero_recognition),
                     !sphero_recognition.empty() && sphero_recognition.Mean() >= 0.95});
  const Sample lab_recognition = OverSeeds(lab, d, [](const MethodOutcome& m) { return m.recognition_vs_measured; });
  targets.push_back({"recognition per behaviour, Pioneer lab, against measured labels ≥ 0.80", Ratio(lab_recognition),
                     !lab_recognition.empty() && lab_recognition.Mean() >= 0.8});
  {
    int grown = 0, balanced = 0, most = 0;
    for (const PlatformOutcomes& p : platforms) {
      for (const SeedOutcome& seed : p.seeds) {
        const MethodOutcome* m = MethodOf(seed, d);
        if (m == nullptr || !m->growth) continue;
        ++grown;
        balanced += m->growth->stop == GrowthStop::kBalanced ? 1 : 0;
        most = std::max(most, m->growth->iterations);
      }
    }
    targets.push_back({"every verified growth stops by balance within 24 iterations",
                       std::to_string(balanced) + " of " + std::to_string(grown) + " balanced, at most " +
                           std::to_string(most) + " iterations",
                       grown > 0 && balanced == grown && most <= 24});
  }
  return targets;
}

std::string TargetsSection(const std::vector<PlatformOutcomes>& platforms) {
  MdTable table({"target (issue 12)", "measured (mean ± sd over seeds)", "verdict"});
  for (const Target& t : Targets(platforms)) table.Add({t.what, t.measured, Verdict(t.measured != "—", t.met)});
  return "## Targets\n\nChecked on the design's method (" + std::string(kDesignMethod) +
         ") unless the row names others.\n\n" + table.Render();
}

std::string AblationSection(const std::vector<PlatformOutcomes>& platforms) {
  const PlatformOutcomes* lab = Find(platforms, "pioneer");
  const PlatformOutcomes* spread = Find(platforms, "pioneer-spread");
  const PlatformOutcomes* sphero = Find(platforms, "sphero");
  struct Row {
    std::string change;
    const PlatformOutcomes* pioneer;
    std::string method;
  };
  const std::vector<Row> rows = {
      {"the paper's path: iterative growth, every tuned behaviour added as collective, Algorithm 1 B2R", spread,
       "iterative unverified, algorithm1"},
      {"+ the lab deployment of the Pioneers (4 × 4 m start area, soft wall push; Sphero unchanged)", lab,
       "iterative unverified, algorithm1"},
      {"+ grounded configuration transfer (similarity by neighbour density, feasibility projection)", lab,
       "iterative unverified, grounded"},
      {"+ verified growth (the ground truth judges each tuned behaviour; exploration; stop rules)", lab,
       std::string(kDesignMethod)},
  };
  MdTable table({"step", "change", "Pioneer: tuned collective", "Pioneer: own library's reward", "Sphero: tuned collective",
                 "Sphero: own library's reward"});
  for (size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    const auto reward = [&](const PlatformOutcomes* p) {
      const Sample s = OverSeeds(p, r.method, [](const MethodOutcome& m) { return MeanOf(m.tuned, &JudgedRun::library_reward); });
      return s.empty() ? std::string("—") : s.Show(0);
    };
    table.Add({std::to_string(i), r.change, Percent(TunedCollective(r.pioneer, r.method)), reward(r.pioneer),
               Percent(TunedCollective(sphero, r.method)), reward(sphero)});
  }
  return "## Ablation: from the paper's path to the design\n\nOne change per row; tuned random configurations "
         "(random presets and uniform draws) collective by the ground truth, and beside it the reward the "
         "method's own library gives the same runs (Σ 5(2f − 1) over the episode, the paper's Fig. 8–9 measure).\n\n" +
         table.Render();
}

std::string PlatformSection(const PlatformOutcomes& p, const OutcomeSpec& spec) {
  std::ostringstream out;
  out << "## " << p.title << "\n\n";
  MdTable table({"method", "collective: random presets", "collective: uniform draws", "collective windows",
                 "contact share", "least Wa", "own library's reward", "library as judge (balanced accuracy)",
                 "recognition vs paper labels", "recognition vs measured labels", "growth: iterations / rejected / balanced",
                 "live: answer collective", "live: first collective window", "live: converged by the library"});
  {
    Sample presets, uniform, windows, contact, reward;
    for (const SeedOutcome& seed : p.seeds) {
      presets.Add(CollectiveShare(seed.untuned, Starts::kPresets));
      uniform.Add(CollectiveShare(seed.untuned, Starts::kUniform));
      windows.Add(MeanOf(seed.untuned, &JudgedRun::ground_truth_share));
      contact.Add(MeanOf(seed.untuned, &JudgedRun::contact_share));
    }
    table.Add({"untuned", Percent(presets), Percent(uniform), Percent(windows), Percent(contact), "", "", "", "", "", "",
               "", "", ""});
  }
  for (const OutcomeMethod& method : spec.methods) {
    const std::string& name = method.name;
    const auto over = [&](auto f) { return OverSeeds(&p, name, f); };
    const Sample wa = over([](const MethodOutcome& m) { return MinWa(m.tuned); });
    std::string growth = "";
    if (method.extraction == Extraction::kIterative) {
      const Sample iterations = over([](const MethodOutcome& m) { return m.growth ? m.growth->iterations : 0.0; });
      const Sample rejected = over([](const MethodOutcome& m) { return m.growth ? m.growth->rejected : 0.0; });
      const Sample balanced = over([](const MethodOutcome& m) { return m.growth && m.growth->balanced ? 1.0 : 0.0; });
      growth = iterations.Show(1) + " / " + rejected.Show(1) + " / " + Percent(balanced);
    }
    table.Add({name, Percent(TunedCollective(&p, name, Starts::kPresets)), Percent(TunedCollective(&p, name, Starts::kUniform)),
               Percent(over([](const MethodOutcome& m) { return MeanOf(m.tuned, &JudgedRun::ground_truth_share); })),
               Percent(over([](const MethodOutcome& m) { return MeanOf(m.tuned, &JudgedRun::contact_share); })),
               wa.empty() ? "—" : MarkdownFixed(wa.Min(), 3),
               over([](const MethodOutcome& m) { return MeanOf(m.tuned, &JudgedRun::library_reward); }).Show(0),
               Ratio(over([](const MethodOutcome& m) { return m.judge_balanced_accuracy; })),
               Ratio(over([](const MethodOutcome& m) { return m.recognition_vs_paper; })),
               Ratio(over([](const MethodOutcome& m) { return m.recognition_vs_measured; })), growth,
               Percent(LiveCollective(&p, name)), FirstCollectiveWindow(p, name),
               Percent(over([](const MethodOutcome& m) {
                 return ShareOf(m.live, [](const LiveRun& l) { return l.converged; });
               }))});
  }
  out << table.Render();
  const std::string paper_key = p.key.rfind("pioneer", 0) == 0 ? "pioneer" : "sphero";
  out << "The paper (Fig. 8–9, judged by its own libraries): iterative "
      << PaperTunedReward(paper_key, Extraction::kIterative) << ", one-shot "
      << PaperTunedReward(paper_key, Extraction::kOneShot) << ", no transfer "
      << PaperTunedReward(paper_key, Extraction::kNone) << "; Table 3 (accuracy, precision, recall): one-shot "
      << PaperTable3(paper_key).one_shot << ", iterative " << PaperTable3(paper_key).iterative << ".\n\n";

  // Presets whose paper label the ground truth does not confirm on most seeds' fresh recordings.
  std::map<std::string, std::pair<int, int>> disagreements;  // name → (disagreeing seeds, seeds)
  std::map<std::string, Sample> shares;
  std::map<std::string, bool> paper_label;
  for (const SeedOutcome& seed : p.seeds) {
    for (const SeedOutcome::PresetVerdict& v : seed.presets) {
      auto& [disagree, seen] = disagreements[v.name];
      disagree += v.paper_collective != v.measured_collective ? 1 : 0;
      ++seen;
      shares[v.name].Add(v.ground_truth_share);
      paper_label[v.name] = v.paper_collective;
    }
  }
  std::vector<std::string> ambiguous;
  for (const auto& [name, counts] : disagreements) {
    if (2 * counts.first >= counts.second && counts.first > 0) {
      ambiguous.push_back(name + " (paper: " + (paper_label[name] ? "collective" : "random") +
                          ", collective windows " + shares[name].Show(0, 100.0) + " %, disagrees on " +
                          std::to_string(counts.first) + " of " + std::to_string(counts.second) + " seeds)");
    }
  }
  out << "Presets the ground truth judges against their paper label on at least half the seeds (fresh "
      << spec.record_seconds << " s recordings): ";
  if (ambiguous.empty()) {
    out << "none.\n\n";
  } else {
    for (size_t i = 0; i < ambiguous.size(); ++i) out << (i ? "; " : "") << ambiguous[i];
    out << ".\n\n";
  }
  return out.str();
}

}  // namespace

std::string OutcomeReport(const std::vector<PlatformOutcomes>& platforms, const OutcomeReportContext& context) {
  std::ostringstream out;
  const OutcomeSpec& spec = context.spec;
  std::string seeds;
  if (!platforms.empty()) {
    for (const SeedOutcome& s : platforms.front().seeds) seeds += (seeds.empty() ? "" : ", ") + std::to_string(s.seed);
  }
  out << "# Outcomes on the robots, judged by the ground truth\n\n"
      << "Does tuning through a transfer library make the robots swarm? Every number that says "
         "\"collective\" here is the library-free ground truth's (engine/recognition/ground_truth.h: "
         "polarisation, largest linked group, spacing in bodies and speed from poses and velocities, with "
         "each platform's thresholds in data/platforms.json); the reward each method's own library gives "
         "the same runs stands beside it. Regenerate with `"
      << context.command << "`.\n\n";
  MdTable setup({"item", "value"});
  setup.Add({"seeds", seeds + " (recordings, growth, starts, tuning swarms and placements; every method's run of a "
                              "start has the same placement and boid swarm)"});
  setup.Add({"starts", "the six random presets (Table 1) and " + std::to_string(spec.uniform_starts) +
                           " configurations drawn uniformly within the platform's bounds, per seed"});
  setup.Add({"episode", std::to_string(spec.episode_windows) + " windows of 10 control ticks; the ground truth "
                                                                  "judges the windows after its 10 s transient"});
  setup.Add({"libraries", "one-shot from " + MarkdownFixed(spec.record_seconds, 0) +
                              " s recordings of the 12 presets; iterative from the 6 random ones, growth runs of " +
                              MarkdownFixed(spec.growth_run_seconds, 0) + " s, at most " +
                              std::to_string(spec.max_growth_iterations) + " iterations"});
  setup.Add({"tuning", "CoMoT, " + std::to_string(spec.tune_budget) + " steps in boid space per start"});
  setup.Add({"live tuning", "the same starts with the robots in the loop (the server's TuneLive): the swarm runs "
                            "its start through the transient, then CoMoT proposes up to " +
                                std::to_string(spec.live_steps) + " windows judged by the library, ending early at "
                                "reward " + MarkdownFixed(spec.live_target_reward, 1) +
                                "; the ground truth watches every window and judges the answer in its own episode"});
  setup.Add({"library as judge", "each library's window verdicts (f ≥ ½) on the seed's shared fresh runs (every "
                                 "start untuned and every method's tuned run) against the ground truth's; "
                                 "balanced accuracy = ½ (TPR + TNR)"});
  setup.Add({"where", context.where});
  out << setup.Render() << TargetsSection(platforms) << AblationSection(platforms);
  for (const PlatformOutcomes& p : platforms) out << PlatformSection(p, spec);
  return out.str();
}

}  // namespace comot::experiments
