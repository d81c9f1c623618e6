# The science: pure C++ with no I/O, no gRPC, no SQLite.
add_library(comot_engine STATIC
  boids/boid_rule.cc
  boids/boid_simulator.cc
  boids/boid_swarm_platform.cc
  coverage/coverage.cc
  features/feature_view.cc
  features/neighbour_grid.cc
  features/temporal_features.cc
  platform/param_sampling.cc
  platform/platform_description.cc
  platform/platform_json.cc
  platform/presets.cc
  platform/swarm_params.cc
  platform/trajectory_features.cc
  recognition/cart.cc
  rl/adam.cc
  rl/mlp.cc
  rl/ppo.cc
  rl/ppo_checkpoint.cc
  recognition/dataset_generator.cc
  recognition/decision_tree.cc
  recognition/evaluation.cc
  recognition/ground_truth.cc
  recognition/knowledge_base.cc
  recognition/labelled_dataset.cc
  recognition/rater.cc
  recognition/uci_csv.cc
  recognition/window_scoring.cc
  transfer/algorithm1.cc
  transfer/feature_distribution.cc
  transfer/grounded_configuration.cc
  transfer/library_growth.cc
  transfer/robot_data.cc
  transfer/robot_recognition.cc
  transfer/live_robot_tuning.cc
  transfer/robot_tuning.cc
  transfer/source_statistics.cc
  transfer/transfer_library.cc
  tuning/comot_policy.cc
  tuning/evaluator.cc
  tuning/tuner.cc
  tuning/tuner_evaluation.cc
  tuning/tuning_environment.cc
)
target_include_directories(comot_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(comot_engine PUBLIC nlohmann_json::nlohmann_json Eigen3::Eigen Threads::Threads)
comot_warnings(comot_engine)
