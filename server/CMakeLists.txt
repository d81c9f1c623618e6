add_subdirectory(core)
# comotd's front-end infrastructure: HTTP/JSON routing on civetweb, the gRPC server, auth, metrics,
# options and signals. The service core and comotd's main build on comot_server_infra.

set(CMAKE_FIND_PACKAGE_TARGETS_GLOBAL ON)
find_package(prometheus-cpp CONFIG REQUIRED)
find_package(civetweb CONFIG REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(spdlog REQUIRED)

# Loaded at run time for HTTPS; see civetweb_openssl_shim.cc for why its SONAME is libssl.so.
add_library(comot_civetweb_openssl MODULE civetweb_openssl_shim.cc)
target_link_libraries(comot_civetweb_openssl PRIVATE OpenSSL::SSL)
# civetweb's dlsym() finds OpenSSL's functions through this library's dependency on libssl.so.3.
target_link_options(comot_civetweb_openssl PRIVATE -Wl,-soname,libssl.so -Wl,--no-as-needed)
comot_warnings(comot_civetweb_openssl)

add_library(comot_server_infra STATIC
  auth.cc
  civetweb_tls.cc
  grpc_metrics_interceptor.cc
  grpc_payload_interceptor.cc
  grpc_server.cc
  http_router.cc
  http_server.cc
  message_fields.cc
  metrics.cc
  process_metrics.cc
  operational_routes.cc
  server_options.cc
  signals.cc
  stream_limits.cc
  stream_reactor.cc
  stream_ticker.cc
  work_pool.cc
)
target_include_directories(comot_server_infra PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(comot_server_infra
  PUBLIC comot_contract gRPC::grpc++ protobuf::libprotobuf prometheus-cpp::core CLI11::CLI11
  PRIVATE gRPC::grpc++_reflection civetweb::civetweb OpenSSL::SSL spdlog::spdlog nlohmann_json::nlohmann_json
          ${CMAKE_DL_LIBS})
target_compile_definitions(comot_server_infra PRIVATE
  COMOT_CIVETWEB_OPENSSL_SHIM="$<TARGET_FILE:comot_civetweb_openssl>")
add_dependencies(comot_server_infra comot_civetweb_openssl)
comot_warnings(comot_server_infra)

if(COMOT_BUILD_TESTS)
  # A blocking HTTP/1.1 client (plain and TLS) and a generic gRPC caller for the loopback tests.
  add_library(comot_server_test_support STATIC test_http_client.cc test_grpc_client.cc)
  target_link_libraries(comot_server_test_support PUBLIC comot_server_infra PRIVATE OpenSSL::SSL)
  comot_warnings(comot_server_test_support)

  function(comot_server_test name)
    add_executable(${name} ${name}.cc)
    target_link_libraries(${name} PRIVATE comot_server_infra comot_server_test_support comot_proto
                          GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE COMOT_SERVER_TESTDATA="${CMAKE_CURRENT_SOURCE_DIR}/testdata")
    comot_warnings(${name})
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 30)
  endfunction()

  comot_server_test(message_fields_test)
  comot_server_test(auth_test)
  comot_server_test(http_server_test)
  comot_server_test(grpc_server_test)
  comot_server_test(server_options_test)
  comot_server_test(signals_test)
endif()

# comotd's services: the comot.v1 gRPC services and their HTTP/JSON twins as thin adapters over the
# service core (conversions per service area, one unary-call shape, one route table), live tuning,
# the core's metrics observer, and the assembled server that comotd_main.cc runs.
add_library(comot_server STATIC
  comotd.cc
  gateway_api.cc
  gateway_conversion.cc
  gateway_service.cc
  grpc_status.cc
  http_routes.cc
  job_api.cc
  job_service.cc
  jobs_conversion.cc
  library_api.cc
  library_conversion.cc
  library_service.cc
  live_tuning.cc
  metrics_observer.cc
  telemetry_api.cc
  telemetry_conversion.cc
  telemetry_service.cc
  tuning_api.cc
  tuning_conversion.cc
  tuning_service.cc
  types_conversion.cc
  ui/ui_routes.cc
)
target_link_libraries(comot_server PUBLIC comot_server_infra comot_service_core comot_proto
                      PRIVATE spdlog::spdlog nlohmann_json::nlohmann_json)
target_compile_definitions(comot_server PRIVATE COMOT_VERSION="${PROJECT_VERSION}")
comot_warnings(comot_server)

# The dashboard's files, embedded: Chart.js from Debian's libjs-chart.js (make deps installs it).
find_file(COMOT_CHART_JS chart.min.js PATHS /usr/share/javascript/chart.js NO_DEFAULT_PATH REQUIRED)
comot_embed_file(comot_server ${CMAKE_CURRENT_SOURCE_DIR}/ui/index.html UiIndexHtml)
comot_embed_file(comot_server ${CMAKE_CURRENT_SOURCE_DIR}/ui/dashboard.js UiDashboardJs)
comot_embed_file(comot_server ${CMAKE_CURRENT_SOURCE_DIR}/ui/dashboard.css UiDashboardCss)
comot_embed_file(comot_server ${COMOT_CHART_JS} UiChartJs)

add_executable(comotd comotd_main.cc)
target_link_libraries(comotd PRIVATE comot_server spdlog::spdlog)
target_compile_definitions(comotd PRIVATE COMOT_VERSION="${PROJECT_VERSION}")
comot_warnings(comotd)

if(COMOT_BUILD_TESTS)
  # comotd end to end on loopback: in-process servers over temporary SQLite files, real gRPC and
  # HTTP clients, and the simulated Sphero swarm as the robots behind test gateways and live tuning.
  function(comot_integration_test name)
    add_executable(${name} ${name}.cc)
    target_link_libraries(${name} PRIVATE comot_server comot_server_test_support comot_sphero comot_gateway_runtime
                          GTest::gtest_main GTest::gmock)
    target_compile_definitions(${name} PRIVATE COMOT_VERSION="${PROJECT_VERSION}"
                               COMOTD_BINARY="$<TARGET_FILE:comotd>")
    comot_warnings(${name})
    gtest_discover_tests(${name} TEST_PREFIX "comotd." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
  endfunction()

  comot_integration_test(api_integration_test)
  comot_integration_test(growth_integration_test)
  comot_integration_test(hostile_clients_integration_test)
  comot_integration_test(comotd_process_integration_test)
  add_dependencies(comotd_process_integration_test comotd)
  comot_integration_test(gateway_process_integration_test)
  target_compile_definitions(gateway_process_integration_test PRIVATE
                             COMOT_GATEWAY_BINARY="$<TARGET_FILE:comot-gateway>")
  add_dependencies(gateway_process_integration_test comot-gateway)
  if(COMOT_BUILD_BLUETOOTH)
    add_dependencies(gateway_process_integration_test fake-bluez)
    target_compile_definitions(gateway_process_integration_test PRIVATE
                               COMOT_FAKE_BLUEZ_BINARY="$<TARGET_FILE:fake-bluez>")
  endif()
endif()
