// docs/results.md from the results of every platform and seed: the paper's tables and figures with
// its numbers beside ours, mean ± sd over seeds, and the SVG pictures the report links.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "experiments/paper/paper_experiment.h"

namespace comot::experiments {

// What the run was, for the report's configuration table.
struct PaperProvenance {
  std::string command;
  std::string knowledge_base;     // hash and how it was made
  std::string policy;             // algorithm, episodes, seed
  std::string source_statistics;  // id and how it was made
  std::vector<std::string> platforms;
  int threads = 1;
  bool quick = false;
  double wall_seconds = 0.0;
  double cpu_seconds = 0.0;  // of all threads: comparable when other work shares the machine
};

struct PaperReport {
  std::string markdown;
  std::vector<std::pair<std::string, std::string>> figures;  // file name, SVG
};

// `figures_link` is the figures folder as the Markdown file links it (e.g. "figures").
PaperReport RenderPaperReport(const PaperSpec& spec, const std::vector<SeedResult>& results,
                              const PaperProvenance& provenance, const std::string& figures_link);

}  // namespace comot::experiments
