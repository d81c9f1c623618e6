// Times data-set generation and CART training at full size and reports the held-out quality of the
// knowledge base for each rater and feature view:
//   knowledge_base_bench [--rows 4000000] [--threads 0]
// Prints one line per (rater, view, training target): generation seconds, training seconds, and
// accuracy per agent-row, per window and per configuration on configurations held out from training.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "engine/recognition/dataset_generator.h"
#include "engine/recognition/evaluation.h"
#include "engine/recognition/knowledge_base.h"

namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace comot;
  int64_t rows = 4'000'000;
  int threads = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--rows") rows = std::atoll(argv[i + 1]);
    if (flag == "--threads") threads = std::atoi(argv[i + 1]);
  }
  std::printf("%-7s %-12s %-7s %9s %9s %7s %7s %9s %9s %9s %9s %9s\n", "rater", "view", "target", "gen_s",
              "train_s", "leaves", "weight", "row_acc", "win_acc", "cfg_acc", "win_prec", "win_rec");
  for (RaterKind rater : {RaterKind::kLocal, RaterKind::kGlobal}) {
    DatasetSpec spec;
    spec.target_rows = rows;
    spec.threads = threads;
    spec.rater.kind = rater;
    const auto generation_start = std::chrono::steady_clock::now();
    Result<GeneratedDataset> data = GenerateDataset(spec);
    const double generation_seconds = SecondsSince(generation_start);
    if (!data.ok()) {
      std::fprintf(stderr, "%s\n", data.status().message().c_str());
      return 1;
    }
    for (FeatureView view : {FeatureView::kRecognition, FeatureView::kRecognition7, FeatureView::kRaw12}) {
     for (TrainingTarget target : {TrainingTarget::kAgent, TrainingTarget::kWindow}) {
      KnowledgeBaseTraining training;
      training.view = view;
      training.target = target;
      training.cart.threads = threads > 0 ? threads : 2;
      const auto train_start = std::chrono::steady_clock::now();
      Result<KnowledgeBase> kb = TrainKnowledgeBase(data->train, training);
      const double train_seconds = SecondsSince(train_start);
      if (!kb.ok()) {
        std::fprintf(stderr, "%s\n", kb.status().message().c_str());
        return 1;
      }
      const Evaluation e = Evaluate(*kb, data->test);
      std::printf("%-7s %-12s %-7s %9.1f %9.1f %7d %7.2f %9.4f %9.4f %9.4f %9.4f %9.4f\n",
                  std::string(RaterName(rater)).c_str(), std::string(ViewName(view)).c_str(),
                  std::string(TargetName(target)).c_str(), generation_seconds, train_seconds,
                  kb->tree().LeafCount(),
                  kb->provenance()["training"]["structured_weight"].get<double>(), e.rows.accuracy(), e.windows.accuracy(), e.configurations.accuracy(),
                  e.windows.precision(), e.windows.recall());
      std::fflush(stdout);
     }
    }
  }
  return 0;
}
