add_library(freeway_harness
  src/commands.cpp
  src/run.cpp
  src/sweep.cpp
  src/report.cpp
  src/ompl_log.cpp
  src/movingai.cpp)
target_include_directories(freeway_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(freeway_harness
  PUBLIC freeway_core freeway_scenarios
  PRIVATE freeway_planner freeway_sim freeway_render)
