cmake_minimum_required(VERSION 3.25)
project(comot VERSION 0.1.0 LANGUAGES CXX)

option(COMOT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(COMOT_BUILD_BENCH "Build the Google Benchmark targets" ON)
option(COMOT_BUILD_GATEWAYS "Build the Bullet-based robot gateway plugins (Pioneer 3-DX)" ON)
option(COMOT_BUILD_BLUETOOTH "Build the Sphero BOLT Bluetooth LE transport (BlueZ over D-Bus, sdbus-c++)" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# A rebuild after `make clean` or in a second clone costs seconds instead of minutes with ccache;
# it is used when installed, never required (make deps does not install it).
find_program(COMOT_CCACHE ccache)
if(COMOT_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${COMOT_CCACHE})
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)

include(cmake/comot_targets.cmake)

# Test and benchmark packages are found first so every subdirectory can define its own targets.
if(COMOT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(COMOT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

add_subdirectory(engine)
add_subdirectory(proto)
add_subdirectory(contract)
add_subdirectory(data)
add_subdirectory(storage)
add_subdirectory(robot_gateways)
add_subdirectory(server)
add_subdirectory(experiments)
add_subdirectory(clients)

if(COMOT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(COMOT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
