add_library(freeway_planner
  src/registry.cpp
  src/budget.cpp
  search/src/search.cpp
  cspace/src/minkowski.cpp
  cspace/src/cspace.cpp
  cspace/src/voronoi.cpp
  cso/src/roadmap.cpp
  cso/src/cso_planner.cpp
  cso/src/rotation_slices.cpp
  ep/src/ep_space.cpp
  ep/src/ep_planner.cpp
  grid/src/grid.cpp)
target_include_directories(freeway_planner PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${CMAKE_CURRENT_SOURCE_DIR}/search/include
  ${CMAKE_CURRENT_SOURCE_DIR}/cspace/include
  ${CMAKE_CURRENT_SOURCE_DIR}/cso/include
  ${CMAKE_CURRENT_SOURCE_DIR}/ep/include
  ${CMAKE_CURRENT_SOURCE_DIR}/grid/include
  ${CMAKE_CURRENT_SOURCE_DIR}/ompl/include)
target_link_libraries(freeway_planner PUBLIC freeway_core PRIVATE PkgConfig::POLYCLIPPING Boost::headers)
if(FREEWAY_WITH_OMPL)
  # OMPL stays private to the planner: users reach its planners through the registry.
  target_sources(freeway_planner PRIVATE ompl/src/ompl_planners.cpp)
  target_include_directories(freeway_planner SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(freeway_planner PRIVATE ${OMPL_LIBRARIES})
  target_compile_definitions(freeway_planner PRIVATE FREEWAY_WITH_OMPL=1)
endif()
