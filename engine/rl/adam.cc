#include "engine/rl/adam.h"

#include <cmath>

namespace comot {

Adam::Adam(std::vector<Eigen::MatrixXd*> parameters, AdamOptions options)
    : parameters_(std::move(parameters)), options_(options) {
  for (const Eigen::MatrixXd* p : parameters_) {
    m_.push_back(Eigen::MatrixXd::Zero(p->rows(), p->cols()));
    v_.push_back(Eigen::MatrixXd::Zero(p->rows(), p->cols()));
  }
}

void Adam::Step(const std::vector<Eigen::MatrixXd*>& gradients) {
  double scale = 1.0;
  if (options_.max_gradient_norm > 0.0) {
    double squared = 0.0;
    for (const Eigen::MatrixXd* g : gradients) squared += g->squaredNorm();
    const double norm = std::sqrt(squared);
    if (norm > options_.max_gradient_norm) scale = options_.max_gradient_norm / norm;
  }
  ++steps_;
  const double correction1 = 1.0 - std::pow(options_.beta1, static_cast<double>(steps_));
  const double correction2 = 1.0 - std::pow(options_.beta2, static_cast<double>(steps_));
  for (size_t i = 0; i < parameters_.size(); ++i) {
    const Eigen::MatrixXd g = *gradients[i] * scale;
    m_[i] = options_.beta1 * m_[i] + (1.0 - options_.beta1) * g;
    v_[i] = options_.beta2 * v_[i] + (1.0 - options_.beta2) * g.cwiseProduct(g);
    parameters_[i]->array() -= options_.learning_rate * (m_[i].array() / correction1) /
                               ((v_[i].array() / correction2).sqrt() + options_.epsilon);
  }
}

}  // namespace comot
