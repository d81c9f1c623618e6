// Environment: the episodic control task an actor-critic learner trains on. Actions are in
// [−1, 1]^n (the learner squashes its Gaussian samples with tanh); each environment scales them
// to its own units.
#pragma once

#include <cstdint>

#include <Eigen/Dense>

namespace comot {

struct Transition {
  Eigen::VectorXd observation;  // after the step
  double reward = 0.0;
  bool done = false;  // the episode ended (time limits included)
};

class Environment {
 public:
  virtual ~Environment() = default;
  virtual int observation_size() const = 0;
  virtual int action_size() const = 0;
  // Starts an episode; everything random in it derives from `seed`.
  virtual Eigen::VectorXd Reset(uint64_t seed) = 0;
  virtual Transition Step(const Eigen::VectorXd& action) = 0;
};

}  // namespace comot
