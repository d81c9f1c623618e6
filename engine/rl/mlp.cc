#include "engine/rl/mlp.h"

#include <cmath>
#include <string>

namespace comot {

Mlp::Mlp(std::vector<int> layer_sizes, Rng& rng, double output_gain) : sizes_(std::move(layer_sizes)) {
  for (size_t l = 0; l + 1 < sizes_.size(); ++l) {
    const int in = sizes_[l], out = sizes_[l + 1];
    const double limit = std::sqrt(6.0 / (in + out)) * (l + 2 == sizes_.size() ? output_gain : 1.0);
    Eigen::MatrixXd w(out, in);
    for (int c = 0; c < in; ++c) {
      for (int r = 0; r < out; ++r) w(r, c) = rng.Uniform(-limit, limit);
    }
    weights_.push_back(std::move(w));
    biases_.push_back(Eigen::MatrixXd::Zero(out, 1));
    weight_grads_.push_back(Eigen::MatrixXd::Zero(out, in));
    bias_grads_.push_back(Eigen::MatrixXd::Zero(out, 1));
  }
}

Eigen::MatrixXd Mlp::Layer(size_t l, const Eigen::MatrixXd& input) const {
  Eigen::MatrixXd z = weights_[l] * input;
  z.colwise() += biases_[l].col(0);
  if (l + 1 < weights_.size()) z = z.array().tanh();
  return z;
}

const Eigen::MatrixXd& Mlp::Forward(const Eigen::MatrixXd& x) {
  activations_.resize(weights_.size() + 1);
  activations_[0] = x;
  for (size_t l = 0; l < weights_.size(); ++l) activations_[l + 1] = Layer(l, activations_[l]);
  return activations_.back();
}

Eigen::MatrixXd Mlp::Predict(const Eigen::MatrixXd& x) const {
  Eigen::MatrixXd a = x;
  for (size_t l = 0; l < weights_.size(); ++l) a = Layer(l, a);
  return a;
}

Eigen::MatrixXd Mlp::Backward(const Eigen::MatrixXd& grad_output) {
  Eigen::MatrixXd delta = grad_output;  // dL/dz of the current layer
  for (size_t l = weights_.size(); l-- > 0;) {
    weight_grads_[l] += delta * activations_[l].transpose();
    bias_grads_[l] += delta.rowwise().sum();
    Eigen::MatrixXd upstream = weights_[l].transpose() * delta;
    if (l > 0) {  // through the tanh that produced activations_[l]
      upstream.array() *= 1.0 - activations_[l].array().square();
    }
    delta = std::move(upstream);
  }
  return delta;
}

std::vector<Eigen::MatrixXd*> Mlp::parameters() {
  std::vector<Eigen::MatrixXd*> out;
  for (size_t l = 0; l < weights_.size(); ++l) {
    out.push_back(&weights_[l]);
    out.push_back(&biases_[l]);
  }
  return out;
}

std::vector<Eigen::MatrixXd*> Mlp::gradients() {
  std::vector<Eigen::MatrixXd*> out;
  for (size_t l = 0; l < weights_.size(); ++l) {
    out.push_back(&weight_grads_[l]);
    out.push_back(&bias_grads_[l]);
  }
  return out;
}

void Mlp::ZeroGradients() {
  for (Eigen::MatrixXd* g : gradients()) g->setZero();
}

size_t Mlp::parameter_count() const {
  size_t n = 0;
  for (size_t l = 0; l < weights_.size(); ++l) n += weights_[l].size() + biases_[l].size();
  return n;
}

std::vector<double> Mlp::Flatten() const {
  std::vector<double> values;
  values.reserve(parameter_count());
  for (size_t l = 0; l < weights_.size(); ++l) {
    values.insert(values.end(), weights_[l].data(), weights_[l].data() + weights_[l].size());
    values.insert(values.end(), biases_[l].data(), biases_[l].data() + biases_[l].size());
  }
  return values;
}

Status Mlp::Unflatten(std::span<const double> values) {
  if (values.size() != parameter_count()) {
    return Status::InvalidArgument("network expects " + std::to_string(parameter_count()) +
                                   " parameters, got " + std::to_string(values.size()));
  }
  for (double v : values) {
    if (!std::isfinite(v)) return Status::InvalidArgument("network parameters must be finite");
  }
  size_t k = 0;
  for (size_t l = 0; l < weights_.size(); ++l) {
    for (Eigen::MatrixXd* m : {&weights_[l], &biases_[l]}) {
      std::copy(values.begin() + static_cast<long>(k), values.begin() + static_cast<long>(k + m->size()), m->data());
      k += static_cast<size_t>(m->size());
    }
  }
  return Status::Ok();
}

}  // namespace comot
