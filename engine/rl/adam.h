// Adam (Kingma & Ba, 2015) over a list of parameter matrices, with optional global gradient-norm
// clipping (PPO's usual 0.5).
#pragma once

#include <vector>

#include <Eigen/Dense>

namespace comot {

struct AdamOptions {
  double learning_rate = 3e-4;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
  double max_gradient_norm = 0.0;  // 0: no clipping
};

class Adam {
 public:
  Adam() = default;
  Adam(std::vector<Eigen::MatrixXd*> parameters, AdamOptions options);

  // One update from gradients matching the parameters in shape and order.
  void Step(const std::vector<Eigen::MatrixXd*>& gradients);
  void set_learning_rate(double rate) { options_.learning_rate = rate; }

  // Optimiser state for checkpoints: step count and both moment estimates.
  long steps() const { return steps_; }
  std::vector<Eigen::MatrixXd>& first_moments() { return m_; }
  std::vector<Eigen::MatrixXd>& second_moments() { return v_; }
  void set_steps(long steps) { steps_ = steps; }

 private:
  std::vector<Eigen::MatrixXd*> parameters_;
  AdamOptions options_;
  std::vector<Eigen::MatrixXd> m_, v_;
  long steps_ = 0;
};

}  // namespace comot
