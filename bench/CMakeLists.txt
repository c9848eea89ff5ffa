# Google Benchmark programs: built by default, run only on request
# (./scripts/bench or build/bench/<name>). Each measures its baseline in the same run.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE freeway_harness freeway_planner freeway_sim freeway_scenarios freeway_render freeway_core benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE
    FREEWAY_SCENARIO_DIR="${FREEWAY_SCENARIO_DIR}"
    FREEWAY_MOVINGAI_DIR="${FREEWAY_MOVINGAI_DIR}")
endforeach()
