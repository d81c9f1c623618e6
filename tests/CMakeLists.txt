function(comot_unit_test name)
  add_executable(${name} unit/${name}.cc)
  target_link_libraries(${name} PRIVATE comot_engine GTest::gtest_main GTest::gmock)
  comot_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

comot_unit_test(swarm_params_test)
comot_unit_test(boid_simulator_test)
comot_unit_test(temporal_features_test)
comot_unit_test(rater_test)
comot_unit_test(uci_csv_test)
comot_unit_test(dataset_generator_test)
comot_unit_test(decision_tree_test)
comot_unit_test(knowledge_base_test)
comot_unit_test(rl_test)
comot_unit_test(tuning_test)
target_link_libraries(tuning_test PRIVATE comot_bundled_data)
comot_unit_test(sphero_sim_test)
target_link_libraries(sphero_sim_test PRIVATE comot_sphero comot_bundled_data)
comot_unit_test(coverage_test)
comot_unit_test(transfer_test)
comot_unit_test(transfer_library_test)
target_link_libraries(transfer_library_test PRIVATE comot_sphero comot_bundled_data)
comot_unit_test(grounded_configuration_test)
target_link_libraries(grounded_configuration_test PRIVATE comot_sphero)
comot_unit_test(ground_truth_test)
target_link_libraries(ground_truth_test PRIVATE comot_sphero comot_bundled_data)
comot_unit_test(platform_json_test)
target_link_libraries(platform_json_test PRIVATE comot_sphero comot_bundled_data)

add_test(NAME comotctl_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/comotctl_test.sh $<TARGET_FILE:comotctl>)
set_tests_properties(comotctl_cli PROPERTIES TIMEOUT 300)
if(TARGET comotd)
  add_test(NAME comotctl_server_cli
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/comotctl_server_test.sh $<TARGET_FILE:comotctl> $<TARGET_FILE:comotd>
                   $<TARGET_FILE:server_test_gateway>)
  set_tests_properties(comotctl_server_cli PROPERTIES TIMEOUT 300)
  add_test(NAME readme_walk_and_listing
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/readme_test.sh ${PROJECT_SOURCE_DIR}/README.md
                   $<TARGET_FILE:comotctl> $<TARGET_FILE:comotd>)
  set_tests_properties(readme_walk_and_listing PROPERTIES TIMEOUT 300)
endif()

# Every Debian package the build and the tests use is one `make deps` / `make test` installs.
add_test(NAME debian_packages_guard
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deps/debian_packages_guard.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(debian_packages_guard PROPERTIES TIMEOUT 300)
