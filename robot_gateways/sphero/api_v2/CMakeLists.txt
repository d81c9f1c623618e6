# The Sphero API v2 codec: packets, command builders, sensor-stream decoding and BLE-notification
# reassembly, as pure code without I/O (docs/sphero-api-v2.md). The BLE transport sits on top of it.
add_library(comot_sphero_api STATIC packet.cc commands.cc sensor_stream.cc reassembler.cc)
target_include_directories(comot_sphero_api PUBLIC ${PROJECT_SOURCE_DIR})
comot_warnings(comot_sphero_api)

if(COMOT_BUILD_TESTS)
  foreach(name packet_test commands_test sensor_stream_test reassembler_test)
    add_executable(${name} ${name}.cc)
    target_link_libraries(${name} PRIVATE comot_sphero_api GTest::gtest_main GTest::gmock)
    comot_warnings(${name})
    gtest_discover_tests(${name} TEST_PREFIX "sphero." DISCOVERY_TIMEOUT 60)
  endforeach()
endif()
