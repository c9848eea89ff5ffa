# freeway slurm against a real single-node Slurm cluster that the test itself starts and
# stops (support_slurm_cluster.hpp). One CTest test for both cases, so they share one cluster
# start; labelled "slurm" so that scripts/sanitize can leave it out (it runs the same
# freeway code that the sweep tests cover, plus Slurm's daemons).
add_executable(test_slurm test_slurm_cluster.cpp)
target_link_libraries(test_slurm PRIVATE freeway_harness GTest::gtest GTest::gtest_main GTest::gmock)
target_compile_definitions(test_slurm PRIVATE
  FREEWAY_SCENARIO_DIR="${FREEWAY_SCENARIO_DIR}"
  FREEWAY_FIXTURE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../fixtures"
  FREEWAY_BINARY="$<TARGET_FILE:freeway>")
add_dependencies(test_slurm freeway)
add_test(NAME SlurmCluster.ArrayMergeStatusResubmit COMMAND test_slurm)
set_tests_properties(SlurmCluster.ArrayMergeStatusResubmit PROPERTIES LABELS slurm TIMEOUT 900
  # The longest test: start it first, so the rest of the suite runs beside it.
  COST 10000)
