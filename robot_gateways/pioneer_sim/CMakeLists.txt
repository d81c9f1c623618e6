# The Pioneer 3-DX swarm simulated in Bullet, behind SwarmPlatform.
find_package(Bullet REQUIRED)

add_library(comot_pioneer_sim STATIC
  differential_drive.cc
  pioneer_robot.cc
  pioneer_swarm.cc
)
target_include_directories(comot_pioneer_sim PUBLIC ${PROJECT_SOURCE_DIR})
# SYSTEM: Bullet's own headers do not pass our warning flags.
target_include_directories(comot_pioneer_sim SYSTEM PUBLIC ${BULLET_INCLUDE_DIRS})
target_link_libraries(comot_pioneer_sim PUBLIC comot_engine ${BULLET_LIBRARIES})
comot_warnings(comot_pioneer_sim)

# The test and the bench live here rather than in tests/ and bench/ so the gateway stays optional.
if(COMOT_BUILD_TESTS)
  add_executable(pioneer_sim_test ${PROJECT_SOURCE_DIR}/tests/unit/pioneer_sim_test.cc)
  target_link_libraries(pioneer_sim_test PRIVATE comot_pioneer_sim comot_bundled_data GTest::gtest_main)
  comot_warnings(pioneer_sim_test)
  gtest_discover_tests(pioneer_sim_test DISCOVERY_TIMEOUT 60)
endif()

if(COMOT_BUILD_BENCH)
  add_executable(pioneer_sim_bench ${PROJECT_SOURCE_DIR}/bench/pioneer_sim_bench.cc)
  target_link_libraries(pioneer_sim_bench PRIVATE comot_pioneer_sim comot_bundled_data)
  comot_warnings(pioneer_sim_bench)
endif()
