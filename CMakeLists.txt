cmake_minimum_required(VERSION 3.25)
project(freeway VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# -ffp-contract=off: no fused multiply-add contraction, so results do not depend on
# the compiler's choice and the exact predicates' error bounds hold.
add_compile_options(-Wall -Wextra -ffp-contract=off)
# Boost 1.74's own headers include its deprecated ones; keep the build output clean.
add_compile_definitions(BOOST_ALLOW_DEPRECATED_HEADERS)

option(FREEWAY_BUILD_TESTS "Build the test suite" ON)
option(FREEWAY_BUILD_BENCH "Build the Google Benchmark programs" ON)
set(FREEWAY_MOVINGAI_DIR "${CMAKE_SOURCE_DIR}/../shared/data/movingai" CACHE PATH
    "Folder with the MovingAI benchmark maps used by the conformance tests")

find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(box2d REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(POLYCLIPPING REQUIRED IMPORTED_TARGET polyclipping)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

set(FREEWAY_SCENARIO_DIR "${CMAKE_SOURCE_DIR}/scenarios/data")

add_subdirectory(core)
add_subdirectory(planner)
add_subdirectory(sim)
add_subdirectory(render)
add_subdirectory(scenarios)
add_subdirectory(harness)
add_subdirectory(apps)

if(FREEWAY_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(FREEWAY_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
