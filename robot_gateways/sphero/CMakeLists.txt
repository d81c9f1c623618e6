# The Sphero BOLT plugin: the command-level robot model and the simulated swarm, and the API v2 codec
# (api_v2/) that real BOLTs speak over Bluetooth LE.
add_library(comot_sphero STATIC bolt_fleet.cc sphero_bolt_model.cc sphero_swarm.cc)
target_link_libraries(comot_sphero PUBLIC comot_engine)
comot_warnings(comot_sphero)
add_subdirectory(api_v2)
add_subdirectory(bolt)
if(COMOT_BUILD_BLUETOOTH)
  add_subdirectory(ble)
endif()
