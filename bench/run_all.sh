#!/usr/bin/env bash
# Runs every benchmark and prints its figures: bench/run_all.sh BUILD_DIR
set -euo pipefail
build=${1:-build}
"$build/bench/boids_bench" --benchmark_counters_tabular=true
"$build/bench/classifier_bench"
"$build/bench/sphero_sim_bench"
"$build/robot_gateways/pioneer_sim/pioneer_sim_bench"
"$build/bench/tuning_bench"
"$build/bench/transfer_bench"
"$build/bench/knowledge_base_bench"
"$build/bench/server_bench"
"$build/bench/sphero_link_bench"
"$build/bench/load_bench"
