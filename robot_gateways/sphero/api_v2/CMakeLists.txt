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

# The fuzz target needs clang's libFuzzer (make test installs clang and its runtime); the rest of the
# project builds with the default compiler, so it is compiled here with clang directly.
if(COMOT_BUILD_TESTS)
  find_program(COMOT_CLANGXX NAMES clang++ clang++-14 REQUIRED)
  set(codec_sources packet.cc commands.cc sensor_stream.cc reassembler.cc codec_fuzzer.cc)
  list(TRANSFORM codec_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
  add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/codec_fuzzer
    COMMAND ${COMOT_CLANGXX} -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
            -I${PROJECT_SOURCE_DIR} ${codec_sources} -o ${CMAKE_CURRENT_BINARY_DIR}/codec_fuzzer
    DEPENDS ${codec_sources}
    COMMENT "Building the Sphero codec fuzzer with clang/libFuzzer"
    VERBATIM)
  add_custom_target(codec_fuzzer ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/codec_fuzzer)
  add_test(NAME sphero.CodecFuzzerSurvives30Seconds
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_codec_fuzzer.sh ${CMAKE_CURRENT_BINARY_DIR}/codec_fuzzer 30)
  set_tests_properties(sphero.CodecFuzzerSurvives30Seconds PROPERTIES TIMEOUT 120)
endif()
