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

# freeway serve (docs/serve.md): the HTTP server (cpp-httplib, Debian's compiled library)
# and the page of web/ with the bundled scenarios embedded in the executable. Its own
# library, linked by the freeway executable only: neither installed nor exported.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
file(GLOB freeway_web_files CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/web/*.html ${CMAKE_SOURCE_DIR}/web/*.js
     ${CMAKE_SOURCE_DIR}/web/*.css)
file(GLOB freeway_bundled_scenarios CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/scenarios/data/*.json
     ${CMAKE_SOURCE_DIR}/scenarios/data/moving/*.json)
list(FILTER freeway_bundled_scenarios EXCLUDE REGEX "\\.schema\\.json$")
set(freeway_embedded "")
foreach(f IN LISTS freeway_web_files)
  get_filename_component(n ${f} NAME)
  list(APPEND freeway_embedded "${n}=${f}")
endforeach()
foreach(f IN LISTS freeway_bundled_scenarios)
  get_filename_component(n ${f} NAME)
  list(APPEND freeway_embedded "scenarios/${n}=${f}")
endforeach()
string(REPLACE ";" "|" freeway_embedded_arg "${freeway_embedded}")
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/serve_embedded.cpp
  COMMAND ${CMAKE_COMMAND} "-DFILES=${freeway_embedded_arg}" -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/serve_embedded.cpp
          -P ${CMAKE_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${freeway_web_files} ${freeway_bundled_scenarios} ${CMAKE_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding web/ and the bundled scenarios" VERBATIM)
add_library(freeway_serve STATIC src/serve.cpp src/serve_files.cpp ${CMAKE_CURRENT_BINARY_DIR}/serve_embedded.cpp)
target_include_directories(freeway_serve PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(freeway_serve PUBLIC freeway_harness PRIVATE freeway_planner freeway_sim freeway_render
                      PkgConfig::HTTPLIB Threads::Threads)
