# Real BOLTs as the lab controller's fleet: one robot's API v2 session over a BoltTransport link,
# and the fleet of them (connect, battery, stream, reconnect, keep-alive). Transport-independent:
# BlueZ (../ble) in a lab, the fake BlueZ in the tests.
add_library(comot_sphero_bolt STATIC bolt_session.cc ble_bolt_fleet.cc)
target_include_directories(comot_sphero_bolt PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(comot_sphero_bolt PUBLIC comot_sphero comot_sphero_api)
comot_warnings(comot_sphero_bolt)

if(COMOT_BUILD_TESTS AND COMOT_BUILD_BLUETOOTH)
  add_executable(ble_bolt_fleet_test ble_bolt_fleet_test.cc)
  target_link_libraries(ble_bolt_fleet_test PRIVATE comot_sphero_bolt comot_sphero_ble comot_fake_bluez
                        comot_gateway_runtime GTest::gtest_main GTest::gmock)
  comot_warnings(ble_bolt_fleet_test)
  gtest_discover_tests(ble_bolt_fleet_test TEST_PREFIX "sphero." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
endif()
