// Mlp: a small fully connected network on Eigen (tanh hidden layers, linear output) with the batch
// forward and backward passes the actor-critic learner needs. Columns are samples. Double precision
// throughout, so a seed reproduces the same weights bit for bit.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Dense>

#include "engine/common/rng.h"
#include "engine/common/status.h"

namespace comot {

class Mlp {
 public:
  Mlp() = default;
  // layer_sizes = {inputs, hidden..., outputs}. Weights: uniform in ±sqrt(6 / (in + out)) (Glorot),
  // scaled by `output_gain` on the last layer (a small gain starts a policy near zero); biases 0.
  Mlp(std::vector<int> layer_sizes, Rng& rng, double output_gain = 1.0);

  int input_size() const { return sizes_.empty() ? 0 : sizes_.front(); }
  int output_size() const { return sizes_.empty() ? 0 : sizes_.back(); }
  const std::vector<int>& layer_sizes() const { return sizes_; }

  // x: input_size × batch. Keeps the activations for the next Backward.
  const Eigen::MatrixXd& Forward(const Eigen::MatrixXd& x);
  // Forward without keeping anything (for acting and evaluation).
  Eigen::MatrixXd Predict(const Eigen::MatrixXd& x) const;
  // grad_output = dL/d(output), output_size × batch, for the last Forward. Adds the parameter
  // gradients to gradients() and returns dL/d(input).
  Eigen::MatrixXd Backward(const Eigen::MatrixXd& grad_output);

  // Weights and biases as one list of matrices (W0, b0, W1, b1, ...), and their gradients.
  std::vector<Eigen::MatrixXd*> parameters();
  std::vector<Eigen::MatrixXd*> gradients();
  void ZeroGradients();

  // All parameters in a fixed order, for artefacts.
  std::vector<double> Flatten() const;
  Status Unflatten(std::span<const double> values);
  size_t parameter_count() const;

 private:
  // Layer l applied to its input: affine, then tanh on hidden layers.
  Eigen::MatrixXd Layer(size_t l, const Eigen::MatrixXd& input) const;

  std::vector<int> sizes_;
  std::vector<Eigen::MatrixXd> weights_, biases_;
  std::vector<Eigen::MatrixXd> weight_grads_, bias_grads_;
  std::vector<Eigen::MatrixXd> activations_;  // input and each layer's output of the last Forward
};

}  // namespace comot
