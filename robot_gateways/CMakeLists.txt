# The robot side: each swarm behind SwarmPlatform (sphero/, pioneer_sim/), the registry that names
# them, and the gateway runtime and binary that connect one to comotd (gateway/).
add_subdirectory(sphero)
if(COMOT_BUILD_GATEWAYS)
  add_subdirectory(pioneer_sim)
endif()

add_library(comot_platforms STATIC platform_registry.cc)
target_include_directories(comot_platforms PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(comot_platforms PUBLIC comot_engine comot_sphero)
if(COMOT_BUILD_GATEWAYS)
  target_link_libraries(comot_platforms PUBLIC comot_pioneer_sim)
  target_compile_definitions(comot_platforms PRIVATE COMOT_WITH_PIONEER)
endif()
if(COMOT_BUILD_BLUETOOTH)
  target_link_libraries(comot_platforms PUBLIC comot_sphero_ble comot_sphero_bolt)
  target_compile_definitions(comot_platforms PRIVATE COMOT_WITH_BLUETOOTH)
endif()
comot_warnings(comot_platforms)

add_subdirectory(gateway)
