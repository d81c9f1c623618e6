# The reliability suite (issue 16): comotd as a real process killed with SIGKILL, loaded and starved
# by slow clients, and (fuzz/) libFuzzer targets for every parser of outside input. ctest runs the
# short forms (label "reliability", each within a minute); `make reliability` the long ones:
# COMOT_RELIABILITY_KILLS for the crash test, bench/load_bench at the issue's sizes, and the fuzzers'
# million executions.
add_subdirectory(harness)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()

function(comot_reliability_test name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE comot_reliability_harness GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE COMOTD_BINARY="$<TARGET_FILE:comotd>")
  add_dependencies(${name} comotd)
  comot_warnings(${name})
  gtest_discover_tests(${name} TEST_PREFIX "reliability." DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 120 LABELS reliability)
endfunction()

comot_reliability_test(load_test)
comot_reliability_test(slow_client_test)
if(TARGET comot-gateway)
  comot_reliability_test(crash_test)
  target_compile_definitions(crash_test PRIVATE COMOT_GATEWAY_BINARY="$<TARGET_FILE:comot-gateway>")
  add_dependencies(crash_test comot-gateway)
endif()
