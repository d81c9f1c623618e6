// PPO (Schulman et al., 2017): clipped-surrogate actor-critic with a tanh-squashed Gaussian policy
// and GAE(λ) advantages.
//
// Why PPO for CoMoT: the reward of a window is noisy (one swarm, ten ticks) and delayed (structure
// takes several windows to form after a change), and the policy must be a deterministic map from
// configuration to perturbation at tuning time. PPO's clipped on-policy updates are robust to noisy
// returns without the replay-buffer and target-network tuning TD3/SAC need, its rollouts parallelise
// over both cores trivially and deterministically (each episode has its own seed, the policy is
// frozen while collecting), and its Gaussian mean, squashed, is the greedy tuner.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "engine/common/rng.h"
#include "engine/rl/adam.h"
#include "engine/rl/environment.h"
#include "engine/rl/mlp.h"

namespace comot {

struct PpoOptions {
  std::vector<int> hidden = {64, 64};
  double gamma = 0.99;
  double gae_lambda = 0.95;
  double clip = 0.2;
  double policy_learning_rate = 3e-4;
  double value_learning_rate = 1e-3;
  double entropy_bonus = 0.0;
  double max_gradient_norm = 0.5;
  double initial_log_std = -0.5;
  double min_log_std = -4.0;  // keeps exploration from collapsing or exploding
  double max_log_std = 1.0;
  int epochs = 10;
  int minibatch = 256;
  int episodes_per_update = 16;
  int threads = 0;  // rollout workers; 0: one per core. The result does not depend on it.
};

// The actor: Gaussian over pre-squash actions u with a state-independent log standard deviation.
// The action is tanh(u); the greedy action is tanh(mean).
class SquashedGaussianPolicy {
 public:
  SquashedGaussianPolicy() = default;
  SquashedGaussianPolicy(int observation_size, int action_size, const std::vector<int>& hidden,
                         double initial_log_std, Rng& rng);

  Eigen::VectorXd Greedy(const Eigen::VectorXd& observation) const;
  // Samples u, returns it with its log-density; the environment gets tanh(u).
  Eigen::VectorXd Sample(const Eigen::VectorXd& observation, Rng& rng, double* log_prob) const;

  Mlp& mean() { return mean_; }
  const Mlp& mean() const { return mean_; }
  Eigen::MatrixXd& log_std() { return log_std_; }
  const Eigen::MatrixXd& log_std() const { return log_std_; }

 private:
  Mlp mean_;
  Eigen::MatrixXd log_std_;  // action_size × 1
};

// Log-density of u under N(mean, diag(exp(log_std))²), per column.
Eigen::RowVectorXd GaussianLogProb(const Eigen::MatrixXd& u, const Eigen::MatrixXd& mean,
                                   const Eigen::MatrixXd& log_std);

struct PpoProgress {
  int episodes_done = 0;
  int episodes_total = 0;
  double mean_episode_return = 0.0;  // over the last update's episodes
  double policy_std = 0.0;           // mean exp(log_std)
};

class PpoLearner {
 public:
  using EnvironmentFactory = std::function<std::unique_ptr<Environment>()>;

  PpoLearner(int observation_size, int action_size, PpoOptions options, uint64_t seed);
  // The optimisers point into the networks, so a learner stays where it was made.
  PpoLearner(const PpoLearner&) = delete;
  PpoLearner& operator=(const PpoLearner&) = delete;

  // Collects episodes_per_update episodes (episode k uses seed Derive(seed, k)) and updates; repeats
  // until `episodes` episodes have been collected in all (counting earlier calls). Returns the
  // return of every episode in order.
  std::vector<double> Train(const EnvironmentFactory& make_environment, int episodes,
                            const std::function<void(const PpoProgress&)>& progress = {});

  const SquashedGaussianPolicy& policy() const { return policy_; }
  SquashedGaussianPolicy& policy() { return policy_; }
  Mlp& value() { return value_; }
  int episodes_done() const { return episodes_done_; }
  void set_episodes_done(int episodes) { episodes_done_ = episodes; }
  Adam& policy_optimiser() { return policy_adam_; }
  Adam& value_optimiser() { return value_adam_; }
  const PpoOptions& options() const { return options_; }

 private:
  struct Episode;
  Episode Collect(Environment& environment, uint64_t episode_index) const;
  void Update(const std::vector<Episode>& episodes, uint64_t update_index);

  PpoOptions options_;
  uint64_t seed_;
  SquashedGaussianPolicy policy_;
  Mlp value_;
  Adam policy_adam_, value_adam_;
  int episodes_done_ = 0;
};

}  // namespace comot
