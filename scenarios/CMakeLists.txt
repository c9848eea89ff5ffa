add_library(freeway_scenarios
  src/json_issues.cpp
  src/load.cpp
  src/json_input.cpp
  src/plan_io.cpp
  src/movingai.cpp
  src/sweep.cpp
  src/generators.cpp
  src/generator_worlds.cpp)
target_include_directories(freeway_scenarios PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                    $<INSTALL_INTERFACE:include>)
target_link_libraries(freeway_scenarios PUBLIC freeway_core nlohmann_json::nlohmann_json)
