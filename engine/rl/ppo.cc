#include "engine/rl/ppo.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>
#include <thread>

namespace comot {
namespace {

constexpr uint64_t kEpisodeStream = 21;
constexpr uint64_t kMinibatchStream = 22;

Eigen::MatrixXd Stack(const std::vector<Eigen::VectorXd>& columns, const std::vector<size_t>& pick) {
  Eigen::MatrixXd out(columns.front().size(), static_cast<Eigen::Index>(pick.size()));
  for (size_t c = 0; c < pick.size(); ++c) out.col(static_cast<Eigen::Index>(c)) = columns[pick[c]];
  return out;
}

}  // namespace

SquashedGaussianPolicy::SquashedGaussianPolicy(int observation_size, int action_size,
                                               const std::vector<int>& hidden, double initial_log_std,
                                               Rng& rng) {
  std::vector<int> sizes = {observation_size};
  sizes.insert(sizes.end(), hidden.begin(), hidden.end());
  sizes.push_back(action_size);
  mean_ = Mlp(sizes, rng, /*output_gain=*/0.01);
  log_std_ = Eigen::MatrixXd::Constant(action_size, 1, initial_log_std);
}

Eigen::VectorXd SquashedGaussianPolicy::Greedy(const Eigen::VectorXd& observation) const {
  return mean_.Predict(observation).col(0).array().tanh();
}

Eigen::VectorXd SquashedGaussianPolicy::Sample(const Eigen::VectorXd& observation, Rng& rng,
                                               double* log_prob) const {
  const Eigen::VectorXd mu = mean_.Predict(observation).col(0);
  Eigen::VectorXd u(mu.size());
  for (Eigen::Index i = 0; i < mu.size(); ++i) u(i) = mu(i) + std::exp(log_std_(i, 0)) * rng.Normal();
  if (log_prob) *log_prob = GaussianLogProb(u, mu, log_std_)(0);
  return u;
}

Eigen::RowVectorXd GaussianLogProb(const Eigen::MatrixXd& u, const Eigen::MatrixXd& mean,
                                   const Eigen::MatrixXd& log_std) {
  const Eigen::ArrayXd inverse_std = (-log_std.col(0).array()).exp();
  const Eigen::MatrixXd z = ((u - mean).array().colwise() * inverse_std).matrix();
  const double constant = -log_std.sum() - 0.5 * static_cast<double>(u.rows()) * std::log(2.0 * std::numbers::pi);
  return (-0.5 * z.array().square().colwise().sum()).matrix() + Eigen::RowVectorXd::Constant(u.cols(), constant);
}

struct PpoLearner::Episode {
  std::vector<Eigen::VectorXd> observations, actions;
  std::vector<double> log_probs, rewards, values;
  double bootstrap = 0.0;  // value of the state after the last step (time limits cut episodes)
  bool terminal = false;
  double Return() const {
    double total = 0.0;
    for (double r : rewards) total += r;
    return total;
  }
};

PpoLearner::PpoLearner(int observation_size, int action_size, PpoOptions options, uint64_t seed)
    : options_(std::move(options)), seed_(seed) {
  Rng rng(seed);
  policy_ = SquashedGaussianPolicy(observation_size, action_size, options_.hidden, options_.initial_log_std, rng);
  std::vector<int> sizes = {observation_size};
  sizes.insert(sizes.end(), options_.hidden.begin(), options_.hidden.end());
  sizes.push_back(1);
  value_ = Mlp(sizes, rng);
  std::vector<Eigen::MatrixXd*> policy_parameters = policy_.mean().parameters();
  policy_parameters.push_back(&policy_.log_std());
  policy_adam_ = Adam(policy_parameters, {options_.policy_learning_rate, 0.9, 0.999, 1e-8, options_.max_gradient_norm});
  value_adam_ = Adam(value_.parameters(), {options_.value_learning_rate, 0.9, 0.999, 1e-8, options_.max_gradient_norm});
}

PpoLearner::Episode PpoLearner::Collect(Environment& environment, uint64_t episode_index) const {
  Rng rng = Rng::Derive(seed_ ^ kEpisodeStream, episode_index);
  Episode episode;
  Eigen::VectorXd observation = environment.Reset(rng.Next());
  while (true) {
    double log_prob = 0.0;
    const Eigen::VectorXd u = policy_.Sample(observation, rng, &log_prob);
    episode.observations.push_back(observation);
    episode.actions.push_back(u);
    episode.log_probs.push_back(log_prob);
    episode.values.push_back(value_.Predict(observation)(0, 0));
    const Transition t = environment.Step(u.array().tanh().matrix());
    episode.rewards.push_back(t.reward);
    observation = t.observation;
    if (t.done) break;
  }
  episode.bootstrap = value_.Predict(observation)(0, 0);
  return episode;
}

std::vector<double> PpoLearner::Train(const EnvironmentFactory& make_environment, int episodes,
                                      const std::function<void(const PpoProgress&)>& progress) {
  std::vector<double> returns;
  const int workers = options_.threads > 0 ? options_.threads
                                            : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<std::unique_ptr<Environment>> environments;
  for (int w = 0; w < workers; ++w) environments.push_back(make_environment());
  while (episodes_done_ < episodes) {
    const int batch = std::min(options_.episodes_per_update, episodes - episodes_done_);
    std::vector<Episode> collected(static_cast<size_t>(batch));
    std::atomic<int> next{0};
    std::vector<std::thread> pool;
    for (int w = 0; w < workers; ++w) {
      pool.emplace_back([&, w] {
        for (int e = next++; e < batch; e = next++) {
          collected[static_cast<size_t>(e)] =
              Collect(*environments[static_cast<size_t>(w)], static_cast<uint64_t>(episodes_done_ + e));
        }
      });
    }
    for (auto& t : pool) t.join();
    Update(collected, static_cast<uint64_t>(episodes_done_));
    episodes_done_ += batch;
    double mean_return = 0.0;
    for (const Episode& e : collected) {
      returns.push_back(e.Return());
      mean_return += e.Return() / batch;
    }
    if (progress) {
      progress({episodes_done_, episodes, mean_return, policy_.log_std().array().exp().mean()});
    }
  }
  return returns;
}

void PpoLearner::Update(const std::vector<Episode>& episodes, uint64_t update_index) {
  std::vector<Eigen::VectorXd> observations, actions;
  std::vector<double> old_log_probs, advantages, returns;
  for (const Episode& e : episodes) {
    const size_t n = e.rewards.size();
    std::vector<double> advantage(n);
    double running = 0.0;
    for (size_t t = n; t-- > 0;) {
      const double next_value = t + 1 < n ? e.values[t + 1] : (e.terminal ? 0.0 : e.bootstrap);
      const double delta = e.rewards[t] + options_.gamma * next_value - e.values[t];
      running = delta + options_.gamma * options_.gae_lambda * running;
      advantage[t] = running;
    }
    for (size_t t = 0; t < n; ++t) {
      observations.push_back(e.observations[t]);
      actions.push_back(e.actions[t]);
      old_log_probs.push_back(e.log_probs[t]);
      advantages.push_back(advantage[t]);
      returns.push_back(advantage[t] + e.values[t]);
    }
  }
  const size_t samples = observations.size();
  if (samples == 0) return;
  double mean = 0.0, variance = 0.0;
  for (double a : advantages) mean += a / static_cast<double>(samples);
  for (double a : advantages) variance += (a - mean) * (a - mean) / static_cast<double>(samples);
  const double scale = 1.0 / (std::sqrt(variance) + 1e-8);
  for (double& a : advantages) a = (a - mean) * scale;

  Rng rng = Rng::Derive(seed_ ^ kMinibatchStream, update_index);
  std::vector<size_t> order(samples);
  for (size_t i = 0; i < samples; ++i) order[i] = i;
  const auto minibatch = static_cast<size_t>(std::max(1, options_.minibatch));
  for (int epoch = 0; epoch < options_.epochs; ++epoch) {
    for (size_t i = samples; i > 1; --i) std::swap(order[i - 1], order[rng.Below(i)]);
    for (size_t first = 0; first < samples; first += minibatch) {
      const std::vector<size_t> pick(order.begin() + static_cast<long>(first),
                                     order.begin() + static_cast<long>(std::min(samples, first + minibatch)));
      const auto b = static_cast<Eigen::Index>(pick.size());
      const Eigen::MatrixXd obs = Stack(observations, pick);
      const Eigen::MatrixXd u = Stack(actions, pick);

      // Policy: gradient of −mean(min(ratio·A, clip(ratio)·A)) − entropy_bonus·H.
      Mlp& mean_net = policy_.mean();
      mean_net.ZeroGradients();
      const Eigen::MatrixXd mu = mean_net.Forward(obs);
      const Eigen::MatrixXd& log_std = policy_.log_std();
      const Eigen::RowVectorXd log_prob = GaussianLogProb(u, mu, log_std);
      const Eigen::ArrayXd inverse_variance = (-2.0 * log_std.col(0).array()).exp();
      Eigen::MatrixXd grad_mu = Eigen::MatrixXd::Zero(mu.rows(), b);
      Eigen::MatrixXd grad_log_std = Eigen::MatrixXd::Zero(log_std.rows(), 1);
      for (Eigen::Index c = 0; c < b; ++c) {
        const size_t s = pick[static_cast<size_t>(c)];
        const double ratio = std::exp(log_prob(c) - old_log_probs[s]);
        const double a = advantages[s];
        const bool clipped = (a > 0.0 && ratio > 1.0 + options_.clip) || (a < 0.0 && ratio < 1.0 - options_.clip);
        if (clipped) continue;
        // d(−ratio·A)/d(log π) = −ratio·A
        const double weight = -ratio * a / static_cast<double>(b);
        const Eigen::ArrayXd diff = (u.col(c) - mu.col(c)).array();
        grad_mu.col(c) = (weight * diff * inverse_variance).matrix();
        grad_log_std.col(0).array() += weight * (diff.square() * inverse_variance - 1.0);
      }
      grad_log_std.array() -= options_.entropy_bonus;  // H = Σ log σ + const
      mean_net.Backward(grad_mu);
      std::vector<Eigen::MatrixXd*> policy_gradients = mean_net.gradients();
      policy_gradients.push_back(&grad_log_std);
      policy_adam_.Step(policy_gradients);
      policy_.log_std() = policy_.log_std().cwiseMax(options_.min_log_std).cwiseMin(options_.max_log_std);

      // Value: 0.5·mean((V − R)²).
      value_.ZeroGradients();
      const Eigen::MatrixXd v = value_.Forward(obs);
      Eigen::MatrixXd grad_v(1, b);
      for (Eigen::Index c = 0; c < b; ++c) {
        grad_v(0, c) = (v(0, c) - returns[pick[static_cast<size_t>(c)]]) / static_cast<double>(b);
      }
      value_.Backward(grad_v);
      value_adam_.Step(value_.gradients());
    }
  }
}

}  // namespace comot
