#include <cmath>

#include <gtest/gtest.h>

#include "engine/rl/adam.h"
#include "engine/rl/mlp.h"
#include "engine/rl/ppo.h"
#include "engine/rl/ppo_checkpoint.h"

namespace comot {
namespace {

TEST(Mlp, GradientsEqualFiniteDifferences) {
  Rng rng(1);
  Mlp net({4, 7, 5, 3}, rng);
  Eigen::MatrixXd x = Eigen::MatrixXd::Random(4, 6);
  Eigen::MatrixXd target = Eigen::MatrixXd::Random(3, 6);
  auto loss = [&](Mlp& m) { return 0.5 * (m.Predict(x) - target).squaredNorm(); };
  net.ZeroGradients();
  const Eigen::MatrixXd y = net.Forward(x);
  const Eigen::MatrixXd grad_input = net.Backward(y - target);
  const std::vector<Eigen::MatrixXd*> params = net.parameters();
  const std::vector<Eigen::MatrixXd*> grads = net.gradients();
  constexpr double h = 1e-6;
  for (size_t p = 0; p < params.size(); ++p) {
    for (Eigen::Index k = 0; k < params[p]->size(); ++k) {
      double& w = params[p]->data()[k];
      const double saved = w;
      w = saved + h;
      const double up = loss(net);
      w = saved - h;
      const double down = loss(net);
      w = saved;
      ASSERT_NEAR(grads[p]->data()[k], (up - down) / (2 * h), 1e-6) << "parameter block " << p << " entry " << k;
    }
  }
  // The input gradient too.
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    const double saved = x.data()[k];
    x.data()[k] = saved + h;
    const double up = loss(net);
    x.data()[k] = saved - h;
    const double down = loss(net);
    x.data()[k] = saved;
    ASSERT_NEAR(grad_input.data()[k], (up - down) / (2 * h), 1e-6);
  }
}

TEST(Mlp, FlattenRoundTripsAndRejectsWrongSizes) {
  Rng rng(2);
  Mlp a({3, 8, 2}, rng), b({3, 8, 2}, rng);
  ASSERT_TRUE(b.Unflatten(a.Flatten()).ok());
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(3, 4);
  EXPECT_EQ(a.Predict(x), b.Predict(x));
  std::vector<double> short_weights = a.Flatten();
  short_weights.pop_back();
  EXPECT_EQ(b.Unflatten(short_weights).message(), "network expects 50 parameters, got 49");
  std::vector<double> bad = a.Flatten();
  bad[3] = std::nan("");
  EXPECT_FALSE(b.Unflatten(bad).ok());
}

TEST(Adam, MinimisesAQuadratic) {
  Eigen::MatrixXd x(3, 1);
  x << 5.0, -3.0, 0.5;
  const Eigen::Vector3d centre(1.0, 2.0, -1.0);
  const Eigen::Vector3d curvature(1.0, 10.0, 0.1);
  Adam adam({&x}, {0.05});
  Eigen::MatrixXd grad(3, 1);
  for (int step = 0; step < 3000; ++step) {
    grad.col(0) = curvature.cwiseProduct(x.col(0) - centre);
    adam.Step({&grad});
  }
  EXPECT_NEAR(x(0), 1.0, 1e-3);
  EXPECT_NEAR(x(1), 2.0, 1e-3);
  EXPECT_NEAR(x(2), -1.0, 1e-2);
}

// Drive a point on a line to a target: observation (x, target), action moves x by ≤ 0.2.
class PointToTarget : public Environment {
 public:
  int observation_size() const override { return 2; }
  int action_size() const override { return 1; }
  Eigen::VectorXd Reset(uint64_t seed) override {
    Rng rng(seed);
    x_ = rng.Uniform(-1, 1);
    target_ = rng.Uniform(-1, 1);
    steps_ = 0;
    return Observe();
  }
  Transition Step(const Eigen::VectorXd& action) override {
    x_ = std::clamp(x_ + 0.2 * action(0), -1.5, 1.5);
    ++steps_;
    return {Observe(), -std::fabs(x_ - target_), steps_ >= 20};
  }
  double distance() const { return std::fabs(x_ - target_); }

 private:
  Eigen::VectorXd Observe() const { return Eigen::Vector2d(x_, target_); }
  double x_ = 0, target_ = 0;
  int steps_ = 0;
};

double GreedyFinalDistance(const SquashedGaussianPolicy& policy) {
  double total = 0;
  for (uint64_t seed = 1000; seed < 1100; ++seed) {
    PointToTarget env;
    Eigen::VectorXd obs = env.Reset(seed);
    for (bool done = false; !done;) {
      const Transition t = env.Step(policy.Greedy(obs));
      obs = t.observation;
      done = t.done;
    }
    total += env.distance();
  }
  return total / 100;
}

TEST(Ppo, LearnsToDriveAPointToItsTargetWithinAFixedBudget) {
  PpoOptions options;
  options.episodes_per_update = 16;
  options.minibatch = 64;
  options.policy_learning_rate = 3e-3;
  options.value_learning_rate = 3e-3;
  options.threads = 2;
  PpoLearner learner(2, 1, options, 7);
  const double before = GreedyFinalDistance(learner.policy());
  learner.Train([] { return std::make_unique<PointToTarget>(); }, 640);
  const double after = GreedyFinalDistance(learner.policy());
  EXPECT_GT(before, 0.4);
  EXPECT_LT(after, 0.08) << "before " << before;
}

TEST(Ppo, SameSeedSamePolicyForAnyThreadCount) {
  PpoOptions options;
  options.episodes_per_update = 8;
  options.hidden = {16};
  options.threads = 1;
  PpoLearner a(2, 1, options, 3);
  options.threads = 2;
  PpoLearner b(2, 1, options, 3);
  a.Train([] { return std::make_unique<PointToTarget>(); }, 32);
  b.Train([] { return std::make_unique<PointToTarget>(); }, 32);
  EXPECT_EQ(a.policy().mean().Flatten(), b.policy().mean().Flatten());
  EXPECT_EQ(a.policy().log_std(), b.policy().log_std());
}

TEST(Ppo, ResumingFromACheckpointContinuesTheSameRun) {
  PpoOptions options;
  options.episodes_per_update = 8;
  options.hidden = {16};
  PpoLearner straight(2, 1, options, 5);
  straight.Train([] { return std::make_unique<PointToTarget>(); }, 48);

  PpoLearner first(2, 1, options, 5);
  first.Train([] { return std::make_unique<PointToTarget>(); }, 24);
  const std::string saved = SaveCheckpoint(first).dump();
  PpoLearner resumed(2, 1, options, 5);
  ASSERT_TRUE(LoadCheckpoint(nlohmann::json::parse(saved), resumed).ok());
  EXPECT_EQ(resumed.episodes_done(), 24);
  resumed.Train([] { return std::make_unique<PointToTarget>(); }, 48);
  EXPECT_EQ(resumed.policy().mean().Flatten(), straight.policy().mean().Flatten());
  EXPECT_EQ(resumed.value().Flatten(), straight.value().Flatten());

  PpoOptions wider = options;
  wider.hidden = {32};
  PpoLearner other(2, 1, wider, 5);
  EXPECT_EQ(LoadCheckpoint(nlohmann::json::parse(saved), other).message(),
            "checkpoint: network shapes differ from this learner's");
  EXPECT_FALSE(LoadCheckpoint(nlohmann::json::object(), other).ok());
}

TEST(Ppo, GaussianLogProbMatchesTheDensity) {
  Eigen::MatrixXd u(2, 1), mean(2, 1), log_std(2, 1);
  u << 0.5, -1.0;
  mean << 0.0, 0.0;
  log_std << std::log(2.0), 0.0;
  const double expected = std::log(std::exp(-0.5 * 0.0625) / (2.0 * std::sqrt(2 * M_PI))) +
                          std::log(std::exp(-0.5) / std::sqrt(2 * M_PI));
  EXPECT_NEAR(GaussianLogProb(u, mean, log_std)(0), expected, 1e-12);
}

}  // namespace
}  // namespace comot
