# comot_gateway_runtime: what makes a robot swarm a gateway of comotd — the spool of unacknowledged
# windows, the run of a RunJob on any SwarmPlatform, and the connection that registers, streams,
# resends and reconnects; and the robot-laptop modes without a growth job — record and upload, and the
# robots' side of TuneLive. comot-gateway (the binary) adds the platform registry and the flags.
find_package(spdlog REQUIRED)

add_library(comot_gateway_runtime STATIC
  gateway_runtime.cc
  recording.cc
  run_executor.cc
  tune_live_client.cc
  window_spool.cc
)
target_include_directories(comot_gateway_runtime PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(comot_gateway_runtime PUBLIC comot_contract comot_engine PRIVATE spdlog::spdlog)
comot_warnings(comot_gateway_runtime)

add_executable(comot-gateway comot_gateway_main.cc)
target_link_libraries(comot-gateway PRIVATE comot_gateway_runtime comot_platforms comot_bundled_data CLI11::CLI11 spdlog::spdlog)
comot_warnings(comot-gateway)

if(COMOT_BUILD_TESTS)
  foreach(name window_spool_test run_executor_test)
    add_executable(${name} ${name}.cc)
    target_link_libraries(${name} PRIVATE comot_gateway_runtime comot_sphero GTest::gtest_main GTest::gmock)
    comot_warnings(${name})
    gtest_discover_tests(${name} TEST_PREFIX "gateway." DISCOVERY_TIMEOUT 60)
  endforeach()
endif()
