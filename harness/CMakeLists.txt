add_library(freeway_harness
  src/commands.cpp
  src/pictures.cpp
  src/results_file.cpp
  src/run.cpp
  src/run_record.cpp
  src/slurm.cpp
  src/slurm_exec.cpp
  src/sweep.cpp
  src/sweep_isolate.cpp
  src/sweep_list.cpp
  src/sweep_one.cpp
  src/sweep_progress.cpp
  src/report.cpp
  src/report_html.cpp
  src/ompl_log.cpp
  src/movingai.cpp
  src/exec_planner.cpp
  src/plugins.cpp
  src/process.cpp)
target_include_directories(freeway_harness PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                  $<INSTALL_INTERFACE:include>)
target_link_libraries(freeway_harness
  PUBLIC freeway_core freeway_scenarios
  PRIVATE freeway_planner freeway_sim freeway_render)
# dlopen, for planner plugins (plugins.cpp).
target_link_libraries(freeway_harness PRIVATE ${CMAKE_DL_LIBS})
