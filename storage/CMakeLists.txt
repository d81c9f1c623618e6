# SQLite persistence for the server: depends on the engine, never the other way round.
find_package(SQLite3 REQUIRED)

add_library(comot_storage STATIC
  clock.cc
  database.cc
  filtered_reads.cc
  frames_codec.cc
  schema.cc
  sqlite_error.cc
  statement.cc
  store.cc
  store_artefacts.cc
  store_jobs.cc
  store_library.cc
  store_platforms.cc
  store_telemetry.cc
  store_transaction.cc
  transaction.cc
  validation.cc
)
target_include_directories(comot_storage PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(comot_storage PUBLIC comot_engine PRIVATE SQLite::SQLite3)
comot_warnings(comot_storage)

if(COMOT_BUILD_TESTS)
  function(comot_storage_test name)
    add_executable(${name} ${name}.cc)
    target_link_libraries(${name} PRIVATE comot_storage GTest::gtest_main GTest::gmock)
    comot_warnings(${name})
    gtest_discover_tests(${name} TEST_PREFIX "storage." DISCOVERY_TIMEOUT 60)
  endfunction()

  comot_storage_test(filtered_reads_test)
  comot_storage_test(frames_codec_test)
  comot_storage_test(schema_test)
  comot_storage_test(store_test)
  comot_storage_test(store_telemetry_test)
  comot_storage_test(store_library_test)
  comot_storage_test(store_jobs_test)
  comot_storage_test(store_transaction_test)
  target_link_libraries(store_test PRIVATE comot_bundled_data)
endif()

if(COMOT_BUILD_BENCH)
  add_executable(storage_bench storage_bench.cc)
  target_link_libraries(storage_bench PRIVATE comot_storage benchmark::benchmark)
  comot_warnings(storage_bench)
endif()
