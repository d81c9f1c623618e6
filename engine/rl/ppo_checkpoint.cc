#include "engine/rl/ppo_checkpoint.h"

#include <cmath>
#include <string>

namespace comot {
namespace {

nlohmann::json MatricesToJson(const std::vector<Eigen::MatrixXd>& matrices) {
  nlohmann::json out = nlohmann::json::array();
  for (const Eigen::MatrixXd& m : matrices) {
    out.push_back(std::vector<double>(m.data(), m.data() + m.size()));
  }
  return out;
}

Status MatricesFromJson(const nlohmann::json& json, std::vector<Eigen::MatrixXd>& matrices,
                        const std::string& what) {
  if (!json.is_array() || json.size() != matrices.size()) {
    return Status::InvalidArgument("checkpoint: " + what + " has the wrong number of blocks");
  }
  for (size_t i = 0; i < matrices.size(); ++i) {
    if (!json[i].is_array() || json[i].size() != static_cast<size_t>(matrices[i].size())) {
      return Status::InvalidArgument("checkpoint: " + what + " block " + std::to_string(i) + " has the wrong size");
    }
    for (Eigen::Index k = 0; k < matrices[i].size(); ++k) {
      const nlohmann::json& value = json[i][static_cast<size_t>(k)];
      if (!value.is_number() || !std::isfinite(value.get<double>())) {
        return Status::InvalidArgument("checkpoint: " + what + " holds a non-finite value");
      }
      matrices[i].data()[k] = value.get<double>();
    }
  }
  return Status::Ok();
}

nlohmann::json AdamToJson(Adam& adam) {
  return {{"steps", adam.steps()},
          {"first_moments", MatricesToJson(adam.first_moments())},
          {"second_moments", MatricesToJson(adam.second_moments())}};
}

Status AdamFromJson(const nlohmann::json& json, Adam& adam, const std::string& what) {
  if (!json.is_object() || !json.contains("steps") || !json["steps"].is_number_integer()) {
    return Status::InvalidArgument("checkpoint: " + what + " optimiser state is missing");
  }
  Status s = MatricesFromJson(json.value("first_moments", nlohmann::json()), adam.first_moments(), what + " moments");
  if (!s.ok()) return s;
  s = MatricesFromJson(json.value("second_moments", nlohmann::json()), adam.second_moments(), what + " moments");
  if (!s.ok()) return s;
  adam.set_steps(json["steps"].get<long>());
  return Status::Ok();
}

}  // namespace

nlohmann::json SaveCheckpoint(PpoLearner& learner) {
  const Eigen::MatrixXd& log_std = learner.policy().log_std();
  return {{"format", "comot.ppo_checkpoint.v1"},
          {"episodes_done", learner.episodes_done()},
          {"policy_layers", learner.policy().mean().layer_sizes()},
          {"policy_weights", learner.policy().mean().Flatten()},
          {"log_std", std::vector<double>(log_std.data(), log_std.data() + log_std.size())},
          {"value_layers", learner.value().layer_sizes()},
          {"value_weights", learner.value().Flatten()},
          {"policy_optimiser", AdamToJson(learner.policy_optimiser())},
          {"value_optimiser", AdamToJson(learner.value_optimiser())}};
}

Status LoadCheckpoint(const nlohmann::json& checkpoint, PpoLearner& learner) {
  if (!checkpoint.is_object() || checkpoint.value("format", "") != "comot.ppo_checkpoint.v1") {
    return Status::InvalidArgument("checkpoint: not a comot PPO checkpoint");
  }
  try {
    if (checkpoint.at("policy_layers").get<std::vector<int>>() != learner.policy().mean().layer_sizes() ||
        checkpoint.at("value_layers").get<std::vector<int>>() != learner.value().layer_sizes()) {
      return Status::InvalidArgument("checkpoint: network shapes differ from this learner's");
    }
    Status s = learner.policy().mean().Unflatten(checkpoint.at("policy_weights").get<std::vector<double>>());
    if (!s.ok()) return Status::InvalidArgument("checkpoint: policy: " + s.message());
    s = learner.value().Unflatten(checkpoint.at("value_weights").get<std::vector<double>>());
    if (!s.ok()) return Status::InvalidArgument("checkpoint: value: " + s.message());
    std::vector<Eigen::MatrixXd> log_std = {learner.policy().log_std()};
    s = MatricesFromJson(nlohmann::json::array({checkpoint.at("log_std")}), log_std, "log_std");
    if (!s.ok()) return s;
    learner.policy().log_std() = log_std[0];
    s = AdamFromJson(checkpoint.at("policy_optimiser"), learner.policy_optimiser(), "policy");
    if (!s.ok()) return s;
    s = AdamFromJson(checkpoint.at("value_optimiser"), learner.value_optimiser(), "value");
    if (!s.ok()) return s;
    learner.set_episodes_done(checkpoint.at("episodes_done").get<int>());
  } catch (const nlohmann::json::exception& e) {
    return Status::InvalidArgument(std::string("checkpoint: malformed (") + e.what() + ")");
  }
  return Status::Ok();
}

}  // namespace comot
