#include "engine/tuning/evaluator.h"

namespace comot {

double BoidWindowEvaluator::operator()(const SwarmParams& params) {
  sim_.SetParams(params);
  double structured = 0.0;
  for (int t = 0; t < ticks_; ++t) {
    sim_.Step(&features_);
    structured += kb_.StructuredFraction(features_);
  }
  return ticks_ > 0 ? structured / ticks_ : 0.0;
}

}  // namespace comot
