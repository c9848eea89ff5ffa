include(GoogleTest)

# One test executable per module; each takes every tests/<module>/*.cpp.
# Fixture folders are passed as compile definitions, never found relative to the
# working directory.
function(freeway_module_test module)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(NOT FREEWAY_WITH_OMPL)
    list(FILTER sources EXCLUDE REGEX "/test_ompl[^/]*\\.cpp$")
  endif()
  # End-to-end picture tests: their own executable, labelled so the sanitizer run skips them.
  list(FILTER sources EXCLUDE REGEX "/test_pictures\\.cpp$")
  if(NOT sources)
    return()
  endif()
  add_executable(test_${module} ${sources})
  target_link_libraries(test_${module} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(test_${module} PRIVATE
    FREEWAY_SCENARIO_DIR="${FREEWAY_SCENARIO_DIR}"
    FREEWAY_FIXTURE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
    FREEWAY_MOVINGAI_DIR="${FREEWAY_MOVINGAI_DIR}"
    FREEWAY_BINARY="$<TARGET_FILE:freeway>")
  if(module STREQUAL "cli" OR module STREQUAL "harness")
    add_dependencies(test_${module} freeway)
  endif()
  gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "FREEWAY_MOVINGAI_DIR=${FREEWAY_MOVINGAI_DIR}")
endfunction()

freeway_module_test(core freeway_core)
freeway_module_test(scenarios freeway_scenarios freeway_core)
freeway_module_test(planner freeway_planner freeway_scenarios freeway_core)
freeway_module_test(sim freeway_sim freeway_scenarios freeway_core)
freeway_module_test(render freeway_render freeway_core)
# Golden images and videos through the freeway binary (tests/render/test_pictures.cpp):
# about 40 s of planning, simulation and drawing that the sanitizers would make several
# times slower without covering code the other tests do not; label "pictures".
add_executable(test_render_pictures ${CMAKE_CURRENT_SOURCE_DIR}/render/test_pictures.cpp)
target_link_libraries(test_render_pictures PRIVATE freeway_render freeway_core GTest::gtest GTest::gtest_main)
target_compile_definitions(test_render_pictures PRIVATE
  FREEWAY_SCENARIO_DIR="${FREEWAY_SCENARIO_DIR}"
  FREEWAY_FIXTURE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
  FREEWAY_MOVINGAI_DIR="${FREEWAY_MOVINGAI_DIR}"
  FREEWAY_BINARY="$<TARGET_FILE:freeway>")
add_dependencies(test_render_pictures freeway)
gtest_discover_tests(test_render_pictures DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS pictures ENVIRONMENT "FREEWAY_MOVINGAI_DIR=${FREEWAY_MOVINGAI_DIR}")
freeway_module_test(harness freeway_harness freeway_planner freeway_sim freeway_scenarios freeway_core)
freeway_module_test(cli freeway_scenarios freeway_core)
# External planners (docs/external-planners.md): Python 3 programs run from the checkout.
freeway_module_test(external freeway_scenarios freeway_core)
target_compile_definitions(test_external PRIVATE FREEWAY_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  FREEWAY_WRONG_VERSION_PLUGIN="$<TARGET_FILE:plugin_wrong_version>"
  FREEWAY_NOT_A_PLUGIN="$<TARGET_FILE:not_a_plugin>")
# Plugins freeway must refuse (tests/external/test_plugin.cpp).
add_library(plugin_wrong_version MODULE external/plugins/wrong_version.cpp)
target_link_libraries(plugin_wrong_version PRIVATE freeway_plugin)
add_library(not_a_plugin MODULE external/plugins/not_a_plugin.cpp)
add_dependencies(test_external freeway plugin_wrong_version not_a_plugin)
# freeway installed into a temporary prefix and examples/plugin/ built against it: the
# `install` label, which scripts/sanitize leaves out (the sanitizer build's libraries need
# its flags in every program that links them; the test checks packaging, not memory).
add_executable(test_install external/install/test_install.cpp)
target_link_libraries(test_install PRIVATE nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(test_install PRIVATE FREEWAY_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  FREEWAY_BUILD_DIR="${CMAKE_BINARY_DIR}" FREEWAY_CXX_COMPILER="${CMAKE_CXX_COMPILER}")
add_dependencies(test_install freeway freeway_harness)
gtest_discover_tests(test_install DISCOVERY_TIMEOUT 60 PROPERTIES LABELS install TIMEOUT 600)

# The planner's sub-modules include only what planner/CMakeLists.txt's table allows, and
# the table has no cycle.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME PlannerModules.Includes
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/planner/check_module_includes.py
          ${CMAKE_SOURCE_DIR}/planner ${FREEWAY_PLANNER_MODULE_TABLE})

# freeway slurm on a real single-node Slurm cluster (tests/slurm/).
add_subdirectory(slurm)

# freeway serve: its JSON API against the running server (tests/serve/, label "serve") and
# its page in Debian's chromium (tests/browser/, label "browser").
add_subdirectory(serve)
add_subdirectory(browser)
