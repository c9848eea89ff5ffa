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
# CI turns warnings into errors (scripts/build sets it when CI=true).
option(FREEWAY_WERROR "Treat compiler warnings as errors" OFF)
if(FREEWAY_WERROR)
  add_compile_options(-Werror)
endif()
# Boost 1.74's own headers include its deprecated ones; keep the build output clean.
add_compile_definitions(BOOST_ALLOW_DEPRECATED_HEADERS)

option(FREEWAY_BUILD_TESTS "Build the test suite" ON)
option(FREEWAY_BUILD_BENCH "Build the Google Benchmark programs" ON)
set(FREEWAY_MOVINGAI_DIR "${CMAKE_SOURCE_DIR}/../shared/data/movingai" CACHE PATH
    "Folder with the MovingAI benchmark maps used by the conformance tests")
option(FREEWAY_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FREEWAY_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)

# scripts/sanitize: one clang configuration with both options for the libraries, the
# tests and the fuzz targets. Every error aborts (no recovery), so CI fails on the first.
if(FREEWAY_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FREEWAY_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT FREEWAY_SANITIZE)
    message(FATAL_ERROR "FREEWAY_BUILD_FUZZ needs clang (libFuzzer) and FREEWAY_SANITIZE=ON: see scripts/sanitize")
  endif()
  # Edge coverage in every library, so libFuzzer sees inside the code it feeds; only the
  # fuzz executables take the full -fsanitize=fuzzer (fuzz/CMakeLists.txt). Measured
  # (docs/testing.md): -fsanitize=fuzzer-no-link's comparison tracing found no more in
  # 30 s runs and made the sanitizer test suite about twice as slow.
  add_compile_options(-fsanitize-coverage=inline-8bit-counters,pc-table)
endif()

find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(box2d REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(POLYCLIPPING REQUIRED IMPORTED_TARGET polyclipping)

# OMPL baselines (planner/ompl/src/ompl_planners.cpp). Debian's libompl-dev has no imported
# target, and its omplConfig.cmake and ompl.pc name a hard-coded libboost_filesystem.so
# (and ODE), so the header and the library are found directly: libompl.so carries its
# own Boost dependencies.
find_path(FREEWAY_OMPL_INCLUDE_DIR ompl/base/SpaceInformation.h PATH_SUFFIXES ompl-1.5 ompl-1.6 ompl)
find_library(FREEWAY_OMPL_LIBRARY NAMES ompl)
if(FREEWAY_OMPL_INCLUDE_DIR AND FREEWAY_OMPL_LIBRARY)
  set(freeway_ompl_found ON)
else()
  set(freeway_ompl_found OFF)
endif()
option(FREEWAY_WITH_OMPL "Build the OMPL planners (ompl-rrtconnect, ompl-rrtstar, ompl-prmstar, ompl-bitstar)"
       ${freeway_ompl_found})
if(FREEWAY_WITH_OMPL)
  if(NOT freeway_ompl_found)
    message(FATAL_ERROR "FREEWAY_WITH_OMPL is ON but OMPL was not found: install libompl-dev or pass -DFREEWAY_WITH_OMPL=OFF")
  endif()
  find_path(FREEWAY_EIGEN_INCLUDE_DIR Eigen/Core PATH_SUFFIXES eigen3)
  set(OMPL_INCLUDE_DIRS ${FREEWAY_OMPL_INCLUDE_DIR})
  if(FREEWAY_EIGEN_INCLUDE_DIR)
    list(APPEND OMPL_INCLUDE_DIRS ${FREEWAY_EIGEN_INCLUDE_DIR})
  endif()
  set(OMPL_LIBRARIES ${FREEWAY_OMPL_LIBRARY} Threads::Threads)
  message(STATUS "OMPL planners: ${FREEWAY_OMPL_LIBRARY}")
endif()

set(FREEWAY_SCENARIO_DIR "${CMAKE_SOURCE_DIR}/scenarios/data")

add_subdirectory(core)
add_subdirectory(planner)
add_subdirectory(sim)
add_subdirectory(render)
add_subdirectory(scenarios)
add_subdirectory(harness)
add_subdirectory(apps)
include(cmake/install.cmake)

if(FREEWAY_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(FREEWAY_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(FREEWAY_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
