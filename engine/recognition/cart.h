// CART trainer: grows the full Gini tree over millions of labelled agent-rows (binary splits
// row[f] <= threshold), which PruneToLeaves then cuts down to a readable rule budget. It works on
// histograms of pre-binned features rather than sorted columns, so one pass over a node's rows per
// feature finds its best split; that is what makes a depth-24 tree on 3.2 M rows take seconds.
#pragma once

#include <cstdint>

#include "engine/common/status.h"
#include "engine/recognition/decision_tree.h"

namespace comot {

struct CartOptions {
  int max_depth = 24;
  int64_t min_samples_leaf = 20;   // rows, not weight
  int64_t min_samples_split = 40;  // rows
  // Candidate thresholds per feature: at most this many quantile bins (2..65535). 0 means exact
  // CART, one bin per distinct value (at most 65535 distinct values per feature).
  int max_bins = 256;
  // Above 1, histograms of large nodes and the binning are built over features in parallel. The
  // tree is bit-identical for any thread count.
  int threads = 1;
};

// rows: row-major n x feature_count finite floats; labels 0/1; weights: optional per-row finite
// weights >= 0 (nullptr means 1 each). Each feature is binned once by quantiles of its values;
// a node's split is the bin edge with the lowest weighted Gini impurity of the children (ties to
// the lowest feature, then the lowest edge), and must lower it by more than rounding noise. The
// stored threshold is the float midpoint between the largest value of the node's left bins and
// the smallest of its right bins, so training rows fall on the side they were counted on.
// Deterministic.
Result<DecisionTree> TrainCart(const float* rows, int64_t n, int feature_count,
                               const uint8_t* labels, const float* weights,
                               const CartOptions& options);

}  // namespace comot
