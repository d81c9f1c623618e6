# comot_contract: what every program that speaks comot.v1 agrees on, written once — the engine's
# types on the wire, the protobuf JSON mapping, what each status code means over HTTP and as an
# exit status, and how a client connects (channel, TLS, bearer token). comotd's front ends, comotctl and comot-gateway link it; it knows neither the
# server nor any client.
add_library(comot_contract STATIC
  client_channel.cc
  proto_json.cc
  status_codes.cc
  token_file.cc
  types_conversion.cc
)
target_include_directories(comot_contract PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(comot_contract PUBLIC comot_proto comot_engine gRPC::grpc++ protobuf::libprotobuf)
comot_warnings(comot_contract)

if(COMOT_BUILD_TESTS)
  foreach(name proto_json_test status_codes_test types_conversion_test)
    add_executable(${name} ${name}.cc)
    target_link_libraries(${name} PRIVATE comot_contract GTest::gtest_main GTest::gmock)
    comot_warnings(${name})
    gtest_discover_tests(${name} TEST_PREFIX "contract." DISCOVERY_TIMEOUT 60)
  endforeach()
endif()
