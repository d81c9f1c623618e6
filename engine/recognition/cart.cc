#include "engine/recognition/cart.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace comot {
namespace {

constexpr int kMaxBinsLimit = 65535;  // codes are uint16
// Rows x features below which starting threads for a node costs more than they save.
constexpr int64_t kParallelWork = int64_t{1} << 17;
// A split must beat the parent's Gini proxy by this share of the node weight: candidates that are
// no better in exact arithmetic then never win on rounding noise alone.
constexpr double kMinRelativeGain = 1e-12;

// Runs fn(0..count-1) on up to `threads` threads, item i on thread i % threads. Items must only
// write their own outputs, which is what keeps results independent of the thread count.
template <typename Fn>
void ParallelFor(int count, int threads, Fn&& fn) {
  threads = std::min(threads, count);
  if (threads <= 1) {
    for (int i = 0; i < count; ++i) fn(i);
    return;
  }
  auto stripe = [&](int first) {
    for (int i = first; i < count; i += threads) fn(i);
  };
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t) workers.emplace_back(stripe, t);
  stripe(0);
  for (std::thread& worker : workers) worker.join();
}

struct Bin {
  double weight[2];
  int64_t count;
};

// Smallest and largest training value in each bin of one feature, ascending.
struct FeatureBins {
  std::vector<float> lower;
  std::vector<float> upper;
};

Status CheckInput(const float* rows, int64_t n, int feature_count, const uint8_t* labels,
                  const float* weights, const CartOptions& options) {
  if (n <= 0) {
    return Status::InvalidArgument("CART: no training rows (n = " + std::to_string(n) + ")");
  }
  if (n > std::numeric_limits<uint32_t>::max()) {
    return Status::InvalidArgument("CART: at most 2^32 - 1 rows, got " + std::to_string(n));
  }
  if (feature_count <= 0) {
    return Status::InvalidArgument("CART: feature_count must be positive, got " +
                                   std::to_string(feature_count));
  }
  if (rows == nullptr || labels == nullptr) {
    return Status::InvalidArgument("CART: rows and labels must not be null");
  }
  if (options.max_depth < 0) {
    return Status::InvalidArgument("CART: max_depth must be >= 0, got " +
                                   std::to_string(options.max_depth));
  }
  if (options.min_samples_leaf < 1) {
    return Status::InvalidArgument("CART: min_samples_leaf must be >= 1, got " +
                                   std::to_string(options.min_samples_leaf));
  }
  if (options.min_samples_split < 2) {
    return Status::InvalidArgument("CART: min_samples_split must be >= 2, got " +
                                   std::to_string(options.min_samples_split));
  }
  if (options.max_bins != 0 && (options.max_bins < 2 || options.max_bins > kMaxBinsLimit)) {
    return Status::InvalidArgument("CART: max_bins must be 0 (exact) or in [2, 65535], got " +
                                   std::to_string(options.max_bins));
  }
  if (options.threads < 1) {
    return Status::InvalidArgument("CART: threads must be >= 1, got " +
                                   std::to_string(options.threads));
  }
  for (int64_t r = 0; r < n; ++r) {
    for (int f = 0; f < feature_count; ++f) {
      if (!std::isfinite(rows[r * feature_count + f])) {
        return Status::InvalidArgument("CART: row " + std::to_string(r) + ", feature " +
                                       std::to_string(f) + " is not finite");
      }
    }
    if (labels[r] > 1) {
      return Status::InvalidArgument("CART: row " + std::to_string(r) + " has label " +
                                     std::to_string(labels[r]) + "; labels must be 0 or 1");
    }
    if (weights != nullptr && !(std::isfinite(weights[r]) && weights[r] >= 0.0f)) {
      return Status::InvalidArgument("CART: row " + std::to_string(r) +
                                     " has a weight that is negative or not finite");
    }
  }
  return Status::Ok();
}

// Order-preserving map of floats to unsigned keys (negatives reversed below the positives).
uint32_t SortKey(float value) {
  uint32_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  return (bits & 0x80000000u) != 0 ? ~bits : bits | 0x80000000u;
}
float FromSortKey(uint32_t key) {
  const uint32_t bits = (key & 0x80000000u) != 0 ? key & 0x7fffffffu : ~key;
  float value;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

// The feature's rows in ascending value order (ties by row), with their sort keys. An LSD radix
// sort: a comparison sort of millions of floats per feature would dominate training.
void SortColumn(const float* rows, int64_t n, int feature_count, int feature,
                std::vector<uint32_t>* keys, std::vector<uint32_t>* order) {
  const size_t count = static_cast<size_t>(n);
  keys->resize(count);
  order->resize(count);
  for (size_t r = 0; r < count; ++r) {
    (*keys)[r] = SortKey(rows[r * feature_count + feature]);
    (*order)[r] = static_cast<uint32_t>(r);
  }
  std::vector<uint32_t> keys_out(count);
  std::vector<uint32_t> order_out(count);
  for (int shift = 0; shift < 32; shift += 8) {
    size_t start[257] = {};
    for (uint32_t key : *keys) ++start[((key >> shift) & 0xffu) + 1];
    if (std::find(start + 1, start + 257, count) != start + 257) continue;  // one digit for all
    for (int d = 0; d < 256; ++d) start[d + 1] += start[d];
    for (size_t i = 0; i < count; ++i) {
      const size_t at = start[((*keys)[i] >> shift) & 0xffu]++;
      keys_out[at] = (*keys)[i];
      order_out[at] = (*order)[i];
    }
    keys->swap(keys_out);
    order->swap(order_out);
  }
}

// Bins one feature and codes its rows: one bin per distinct value when they fit, else consecutive
// runs of distinct values holding about n / max_bins rows each.
Status MakeBins(const float* rows, int64_t n, int feature_count, int feature, int max_bins,
                FeatureBins* out, std::vector<uint16_t>* codes) {
  std::vector<uint32_t> keys;
  std::vector<uint32_t> order;
  SortColumn(rows, n, feature_count, feature, &keys, &order);
  // Runs of equal values; -0 and +0 have adjacent keys and compare equal, so they share one.
  auto same = [&](int64_t i, int64_t j) { return FromSortKey(keys[i]) == FromSortKey(keys[j]); };
  int64_t distinct = 1;
  for (int64_t i = 1; i < n; ++i) distinct += same(i, i - 1) ? 0 : 1;
  if (max_bins == 0 && distinct > kMaxBinsLimit) {
    return Status::InvalidArgument("CART: feature " + std::to_string(feature) + " has " +
                                   std::to_string(distinct) +
                                   " distinct values; exact CART (max_bins = 0) supports at most "
                                   "65535, use max_bins");
  }
  const bool every_value = max_bins == 0 || distinct <= max_bins;
  // Otherwise a bin closes at the end of the run that reaches the next quantile cut
  // k * n / max_bins. The next cut is then the first above the run, so a heavy value does not
  // leave a trail of tiny bins behind it, and at most max_bins bins come out.
  codes->resize(static_cast<size_t>(n));
  int64_t next_cut = 1;
  int64_t start = 0;
  for (int64_t i = 0; i < n;) {
    int64_t end = i + 1;
    while (end < n && same(end, i)) ++end;
    const uint16_t bin = static_cast<uint16_t>(out->upper.size());
    for (int64_t j = i; j < end; ++j) (*codes)[order[j]] = bin;
    if (every_value || end * max_bins >= next_cut * n) {
      out->lower.push_back(FromSortKey(keys[start]));
      out->upper.push_back(FromSortKey(keys[end - 1]));
      next_cut = end * max_bins / n + 1;
      start = end;
    }
    i = end;
  }
  return Status::Ok();
}

// A float strictly below `high` and not below `low` (low < high): the midpoint, unless rounding to
// float lands it on `high`, which would send rows holding `high` to the wrong side.
float Midpoint(float low, float high) {
  const float middle = static_cast<float>((static_cast<double>(low) + high) * 0.5);
  return middle < high ? middle : low;
}

struct Split {
  bool found = false;
  int feature = -1;
  int bin = -1;       // rows in bins <= bin go left
  int next_bin = -1;  // the node's first non-empty bin after `bin`
  double score = 0.0;
  double left_weight[2] = {0, 0};
};

// Gini proxy of one side: sum of squared class weights over the weight. Minimising the weighted
// Gini impurity of the children is maximising the sum of this over both.
double GiniProxy(double w0, double w1) {
  const double total = w0 + w1;
  return total > 0.0 ? (w0 * w0 + w1 * w1) / total : 0.0;
}

template <typename Code>
class Trainer {
 public:
  // `codes` are the rows' bins, one column per feature.
  Trainer(const uint8_t* labels, const float* weights, int64_t n, int feature_count,
          const CartOptions& options, std::vector<FeatureBins> bins,
          std::vector<std::vector<uint16_t>> codes)
      : labels_(labels),
        weights_(weights),
        n_(n),
        feature_count_(feature_count),
        options_(options),
        bins_(std::move(bins)),
        codes_(feature_count),
        offset_(feature_count + 1, 0),
        index_(static_cast<size_t>(n)),
        spill_(static_cast<size_t>(n)),
        label_(static_cast<size_t>(n)),
        weight_(static_cast<size_t>(n)) {
    for (int f = 0; f < feature_count_; ++f) {
      offset_[f + 1] = offset_[f] + bins_[f].upper.size();
      if constexpr (std::is_same_v<Code, uint16_t>) {
        codes_[f] = std::move(codes[f]);
      } else {
        codes_[f].resize(codes[f].size());
        for (size_t r = 0; r < codes[f].size(); ++r) codes_[f][r] = static_cast<Code>(codes[f][r]);
      }
    }
    for (size_t r = 0; r < index_.size(); ++r) index_[r] = static_cast<uint32_t>(r);
  }

  DecisionTree Train() {
    // Depth-first, left child on top, so nodes come out in preorder as the rest of the engine
    // expects; a pending node may carry its histogram, made by the subtraction trick.
    struct Task {
      uint32_t begin;
      uint32_t end;
      int depth;
      int32_t parent;
      bool right;
      int histogram;  // -1: build it when needed
    };
    std::vector<TreeNode> nodes;
    std::vector<Task> stack = {{0, static_cast<uint32_t>(n_), 0, -1, false, -1}};
    while (!stack.empty()) {
      Task task = stack.back();
      stack.pop_back();
      const int32_t index = static_cast<int32_t>(nodes.size());
      nodes.emplace_back();
      if (task.parent >= 0) {
        (task.right ? nodes[task.parent].right : nodes[task.parent].left) = index;
      }
      const int64_t rows = task.end - task.begin;
      Gather(task.begin, task.end, nodes[index].weight);
      const double w0 = nodes[index].weight[0];
      const double w1 = nodes[index].weight[1];
      Split split;
      if (Splittable(rows, w0, w1, task.depth)) {
        if (task.histogram < 0 && !WorthKeeping(task.begin, task.end)) {
          split = SmallNodeSplit(task.begin, task.end, w0, w1);
        } else {
          if (task.histogram < 0) {
            task.histogram = Acquire();
            Build(task.histogram, task.begin, task.end);
          }
          split = DenseSplit(Histogram(task.histogram), rows, w0, w1);
        }
      }
      if (!split.found) {
        Release(task.histogram);
        continue;
      }
      nodes[index].feature = split.feature;
      nodes[index].threshold = Midpoint(bins_[split.feature].upper[split.bin],
                                        bins_[split.feature].lower[split.next_bin]);

      const uint32_t middle = Partition(task.begin, task.end, split.feature, split.bin);
      Task left{task.begin, middle, task.depth + 1, index, false, -1};
      Task right{middle, task.end, task.depth + 1, index, true, -1};
      const bool left_splits = Splittable(middle - task.begin, split.left_weight[0],
                                          split.left_weight[1], task.depth + 1);
      const bool right_splits = Splittable(task.end - middle, w0 - split.left_weight[0],
                                           w1 - split.left_weight[1], task.depth + 1);
      const bool left_smaller = middle - task.begin <= task.end - middle;
      Task& small = left_smaller ? left : right;
      Task& large = left_smaller ? right : left;
      if ((left_smaller ? right_splits : left_splits) && WorthKeeping(large.begin, large.end)) {
        // Subtraction trick: only the smaller child's rows are histogrammed; the parent's
        // histogram (it has one: it is larger still) minus it is the larger child's.
        const int built = Acquire();
        Gather(small.begin, small.end, nullptr);
        Build(built, small.begin, small.end);
        Bin* parent = Histogram(task.histogram);
        const Bin* child = Histogram(built);
        for (size_t b = 0; b < offset_.back(); ++b) {
          parent[b].weight[0] -= child[b].weight[0];
          parent[b].weight[1] -= child[b].weight[1];
          parent[b].count -= child[b].count;
        }
        large.histogram = task.histogram;
        if ((left_smaller ? left_splits : right_splits) && WorthKeeping(small.begin, small.end)) {
          small.histogram = built;
        } else {
          Release(built);
        }
      } else {
        Release(task.histogram);
      }
      stack.push_back(right);
      stack.push_back(left);
    }
    // Parents as exact sums of their children, the invariant pruning and TreeFromRules rely on.
    for (size_t i = nodes.size(); i-- > 0;) {
      TreeNode& node = nodes[i];
      if (node.is_leaf()) continue;
      for (int c = 0; c < 2; ++c) {
        node.weight[c] = nodes[node.left].weight[c] + nodes[node.right].weight[c];
      }
    }
    return DecisionTree(feature_count_, std::move(nodes));
  }

 private:
  bool Splittable(int64_t rows, double w0, double w1, int depth) const {
    return depth < options_.max_depth && rows >= options_.min_samples_split &&
           rows >= 2 * options_.min_samples_leaf && w0 > 0.0 && w1 > 0.0;
  }

  // A histogram is kept for a pending node only if building it from its rows would cost more
  // than the histogram's size; this also bounds the memory pending histograms take to O(n).
  bool WorthKeeping(uint32_t begin, uint32_t end) const {
    return static_cast<int64_t>(end - begin) * feature_count_ >=
           static_cast<int64_t>(offset_.back());
  }

  // Copies the labels and weights of index_[begin, end) into label_/weight_ for the histogram
  // passes, optionally summing the class weights.
  void Gather(uint32_t begin, uint32_t end, double* class_weight) {
    double sums[2] = {0, 0};
    for (uint32_t i = begin; i < end; ++i) {
      const uint32_t row = index_[i];
      const uint8_t label = labels_[row];
      const double weight = weights_ == nullptr ? 1.0 : weights_[row];
      label_[i - begin] = label;
      weight_[i - begin] = weight;
      sums[label] += weight;
    }
    if (class_weight != nullptr) {
      class_weight[0] = sums[0];
      class_weight[1] = sums[1];
    }
  }

  // Histograms of index_[begin, end), whose labels and weights Gather has just copied.
  void Build(int histogram, uint32_t begin, uint32_t end) {
    Bin* bins = Histogram(histogram);
    const int64_t rows = end - begin;
    const int threads = rows * feature_count_ >= kParallelWork ? options_.threads : 1;
    ParallelFor(feature_count_, threads,
                [&](int f) { Accumulate(f, begin, rows, bins + offset_[f]); });
  }

  // Evaluates the edge after each of feature f's non-empty bins, which for_each_bin(fn) visits in
  // ascending order as fn(bin, totals) until fn returns false. Ties keep the earlier edge.
  template <typename ForEachBin>
  void ScanFeature(int f, int64_t rows, double w0, double w1, ForEachBin for_each_bin,
                   Split* best) const {
    const int64_t min_leaf = options_.min_samples_leaf;
    double left0 = 0.0;
    double left1 = 0.0;
    int64_t left_rows = 0;
    bool awaiting_next = false;
    for_each_bin([&](int bin, const Bin& totals) {
      if (awaiting_next) {
        best->next_bin = bin;
        awaiting_next = false;
      }
      left0 += totals.weight[0];
      left1 += totals.weight[1];
      left_rows += totals.count;
      if (rows - left_rows < min_leaf) return false;  // no later edge leaves enough on the right
      if (left_rows < min_leaf) return true;
      const double score = GiniProxy(left0, left1) + GiniProxy(w0 - left0, w1 - left1);
      if (score > best->score) {
        best->found = true;
        best->feature = f;
        best->bin = bin;
        best->score = score;
        best->left_weight[0] = left0;
        best->left_weight[1] = left1;
        awaiting_next = true;
      }
      return true;
    });
  }

  Split NoSplit(double w0, double w1) const {
    Split none;
    none.score = GiniProxy(w0, w1) + kMinRelativeGain * (w0 + w1);
    return none;
  }

  // Edges after empty bins split the node's rows like the edge before them; skipping them keeps
  // the lowest such edge, as the tie rule wants.
  void ScanHistogram(int f, const Bin* bins, int64_t rows, double w0, double w1,
                     Split* best) const {
    const int count = static_cast<int>(offset_[f + 1] - offset_[f]);
    ScanFeature(
        f, rows, w0, w1,
        [&](auto&& fn) {
          for (int b = 0; b < count; ++b) {
            if (bins[b].count != 0 && !fn(b, bins[b])) return;
          }
        },
        best);
  }

  // One feature's histogram of index_[begin, begin + rows), from the labels Gather copied.
  void Accumulate(int f, uint32_t begin, int64_t rows, Bin* bins) const {
    std::fill(bins, bins + (offset_[f + 1] - offset_[f]), Bin{{0, 0}, 0});
    const Code* column = codes_[f].data();
    const uint32_t* index = index_.data() + begin;
    for (int64_t i = 0; i < rows; ++i) {
      Bin& bin = bins[column[index[i]]];
      bin.weight[label_[i]] += weight_[i];
      ++bin.count;
    }
  }

  Split DenseSplit(const Bin* histogram, int64_t rows, double w0, double w1) const {
    Split best = NoSplit(w0, w1);
    for (int f = 0; f < feature_count_; ++f) {
      ScanHistogram(f, histogram + offset_[f], rows, w0, w1, &best);
    }
    return best;
  }

  // Nodes too small to keep a histogram for: each feature is scanned from a one-feature
  // histogram, or, when its bins far outnumber the rows (exact CART has thousands), from the
  // rows sorted by bin, at O(rows log rows) instead of O(bins). Sorting by (bin, position) sums
  // each bin in the same order as a histogram does, so both ways find the very same split.
  Split SmallNodeSplit(uint32_t begin, uint32_t end, double w0, double w1) {
    constexpr int64_t kSortAboveBinsPerRow = 16;
    Split best = NoSplit(w0, w1);
    const uint32_t rows = end - begin;
    for (int f = 0; f < feature_count_; ++f) {
      const int64_t bins = static_cast<int64_t>(offset_[f + 1] - offset_[f]);
      if (bins <= kSortAboveBinsPerRow * rows) {
        feature_histogram_.resize(static_cast<size_t>(bins));
        Accumulate(f, begin, rows, feature_histogram_.data());
        ScanHistogram(f, feature_histogram_.data(), rows, w0, w1, &best);
        continue;
      }
      const Code* column = codes_[f].data();
      sorted_.resize(rows);
      for (uint32_t i = 0; i < rows; ++i) {
        sorted_[i] = uint64_t{column[index_[begin + i]]} << 32 | i;
      }
      std::sort(sorted_.begin(), sorted_.end());
      ScanFeature(
          f, rows, w0, w1,
          [&](auto&& fn) {
            for (uint32_t i = 0; i < rows;) {
              const uint64_t bin = sorted_[i] >> 32;
              Bin totals{{0, 0}, 0};
              for (; i < rows && sorted_[i] >> 32 == bin; ++i) {
                const uint32_t at = static_cast<uint32_t>(sorted_[i]);
                totals.weight[label_[at]] += weight_[at];
                ++totals.count;
              }
              if (!fn(static_cast<int>(bin), totals)) return;
            }
          },
          &best);
    }
    return best;
  }

  // Stable, so each node's row indices stay ascending and its column reads move forward in memory.
  uint32_t Partition(uint32_t begin, uint32_t end, int feature, int bin) {
    const Code* column = codes_[feature].data();
    uint32_t kept = begin;
    uint32_t spilled = 0;
    for (uint32_t i = begin; i < end; ++i) {
      const uint32_t row = index_[i];
      const bool left = column[row] <= bin;
      index_[kept] = row;
      spill_[spilled] = row;
      kept += left ? 1 : 0;
      spilled += left ? 0 : 1;
    }
    std::copy(spill_.begin(), spill_.begin() + spilled, index_.begin() + kept);
    return kept;
  }

  int Acquire() {
    if (!free_.empty()) {
      const int histogram = free_.back();
      free_.pop_back();
      return histogram;
    }
    pool_.emplace_back(offset_.back());
    return static_cast<int>(pool_.size()) - 1;
  }
  void Release(int histogram) {
    if (histogram >= 0) free_.push_back(histogram);
  }
  Bin* Histogram(int histogram) { return pool_[histogram].data(); }

  const uint8_t* labels_;
  const float* weights_;
  const int64_t n_;
  const int feature_count_;
  const CartOptions options_;
  const std::vector<FeatureBins> bins_;
  std::vector<std::vector<Code>> codes_;
  std::vector<size_t> offset_;   // feature f's bins start at offset_[f] in a histogram
  std::vector<uint32_t> index_;  // row indices, each node's rows contiguous
  std::vector<uint32_t> spill_;
  std::vector<uint8_t> label_;  // the current node's labels and weights, in index_ order
  std::vector<double> weight_;
  std::vector<Bin> feature_histogram_;  // SmallNodeSplit's scratch
  std::vector<uint64_t> sorted_;        // and its (bin, position) keys
  std::vector<std::vector<Bin>> pool_;
  std::vector<int> free_;
};

template <typename Code>
DecisionTree TrainWith(const uint8_t* labels, const float* weights, int64_t n, int feature_count,
                       const CartOptions& options, std::vector<FeatureBins> bins,
                       std::vector<std::vector<uint16_t>> codes) {
  return Trainer<Code>(labels, weights, n, feature_count, options, std::move(bins),
                       std::move(codes))
      .Train();
}

}  // namespace

Result<DecisionTree> TrainCart(const float* rows, int64_t n, int feature_count,
                               const uint8_t* labels, const float* weights,
                               const CartOptions& options) {
  Status input = CheckInput(rows, n, feature_count, labels, weights, options);
  if (!input.ok()) return input;
  std::vector<FeatureBins> bins(feature_count);
  std::vector<std::vector<uint16_t>> codes(feature_count);
  std::vector<Status> binned(feature_count);
  ParallelFor(feature_count, options.threads, [&](int f) {
    binned[f] = MakeBins(rows, n, feature_count, f, options.max_bins, &bins[f], &codes[f]);
  });
  size_t widest = 0;
  for (int f = 0; f < feature_count; ++f) {
    if (!binned[f].ok()) return binned[f];
    widest = std::max(widest, bins[f].upper.size());
  }
  if (widest <= 256) {
    return TrainWith<uint8_t>(labels, weights, n, feature_count, options, std::move(bins),
                              std::move(codes));
  }
  return TrainWith<uint16_t>(labels, weights, n, feature_count, options, std::move(bins),
                             std::move(codes));
}

}  // namespace comot
