add_library(freeway_planner
  src/registry.cpp
  src/budget.cpp
  src/minkowski.cpp
  src/cspace.cpp
  src/roadmap.cpp
  src/cso.cpp
  src/se2.cpp
  src/search.cpp
  src/ep_graph.cpp
  src/ep_space.cpp
  src/ep_planner.cpp
  src/grid.cpp)
target_include_directories(freeway_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(freeway_planner PUBLIC freeway_core PRIVATE PkgConfig::POLYCLIPPING Boost::headers)
if(FREEWAY_WITH_OMPL)
  # OMPL stays private to the planner: users reach its planners through the registry.
  target_sources(freeway_planner PRIVATE src/ompl_planners.cpp)
  target_include_directories(freeway_planner SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(freeway_planner PRIVATE ${OMPL_LIBRARIES})
  target_compile_definitions(freeway_planner PRIVATE FREEWAY_WITH_OMPL=1)
endif()
