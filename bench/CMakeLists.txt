function(comot_benchmark name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE comot_engine comot_bundled_data benchmark::benchmark)
  comot_warnings(${name})
endfunction()

comot_benchmark(boids_bench)
comot_benchmark(classifier_bench)
comot_benchmark(sphero_sim_bench)
target_link_libraries(sphero_sim_bench PRIVATE comot_sphero)
# A plain program: data-set generation and CART training take minutes, not micro-iterations.
add_executable(knowledge_base_bench knowledge_base_bench.cc)
target_link_libraries(knowledge_base_bench PRIVATE comot_engine)
comot_warnings(knowledge_base_bench)

add_executable(tuning_bench tuning_bench.cc)
target_link_libraries(tuning_bench PRIVATE comot_engine comot_bundled_data)
comot_warnings(tuning_bench)

add_executable(transfer_bench transfer_bench.cc)
target_link_libraries(transfer_bench PRIVATE comot_engine comot_bundled_data comot_sphero)
comot_warnings(transfer_bench)

# comotd on loopback: telemetry ingest, memory over a sustained ingest run, Tune latency, HTTP rate.
add_executable(server_bench server_bench.cc)
target_link_libraries(server_bench PRIVATE comot_server comot_sphero CLI11::CLI11)
comot_warnings(server_bench)

# RebuildLibrary and the growth job's store reads over 64 k – 1 M stored telemetry windows (issue 16).
add_executable(library_rebuild_bench library_rebuild_bench.cc)
target_link_libraries(library_rebuild_bench PRIVATE comot_service_core comot_sphero benchmark::benchmark)
comot_warnings(library_rebuild_bench)

# comotd the process under issue 16's load: streams, Tune and /healthz beside them, slow HTTP
# connections. Its driver is the reliability suite's (tests/reliability/harness), built with the tests.
if(TARGET comot_reliability_harness)
  add_executable(load_bench load_bench.cc)
  target_link_libraries(load_bench PRIVATE comot_reliability_harness CLI11::CLI11)
  target_compile_definitions(load_bench PRIVATE COMOTD_BINARY="$<TARGET_FILE:comotd>")
  add_dependencies(load_bench comotd)
  comot_warnings(load_bench)
endif()

if(COMOT_BUILD_GATEWAYS)
  add_executable(gateway_bench gateway_bench.cc)
  target_link_libraries(gateway_bench PRIVATE comot_server comot_gateway_runtime comot_pioneer_sim comot_bundled_data
                        CLI11::CLI11)
  comot_warnings(gateway_bench)
endif()

add_executable(sphero_link_bench sphero_link_bench.cc)
target_link_libraries(sphero_link_bench PRIVATE comot_sphero_api benchmark::benchmark)
if(COMOT_BUILD_BLUETOOTH)
  target_link_libraries(sphero_link_bench PRIVATE comot_sphero_ble comot_fake_bluez comot_sphero_bolt)
  target_compile_definitions(sphero_link_bench PRIVATE COMOT_WITH_BLUETOOTH)
endif()
comot_warnings(sphero_link_bench)
