# What the reliability suite and bench/load_bench share: comotd as a child process, the clients that
# load, starve and check it (telemetry streams, latency probes, slow HTTP connections, the checks on
# what the store holds), and the load scenario with its report.
add_library(comot_reliability_harness STATIC
  comot_api.cc
  comotd_child.cc
  healthz.cc
  latency_probe.cc
  load_report.cc
  load_scenario.cc
  process_status.cc
  scratch_directory.cc
  slow_http_connections.cc
  sphero_windows.cc
  stored_database.cc
  stored_once.cc
  telemetry_streams.cc
)
target_link_libraries(comot_reliability_harness
  PUBLIC comot_contract comot_storage comot_server_test_support gRPC::grpc++
  PRIVATE comot_sphero)
comot_warnings(comot_reliability_harness)
