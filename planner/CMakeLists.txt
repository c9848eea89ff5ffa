# The planner is a stack of sub-modules, each its own static library with its public
# headers under <module>/include/freeway/planner/<module>/. The table below is the one
# declaration of which module may use which: it gives each target its links (so a module
# cannot include a header of one it does not link), and the test PlannerModules.Includes
# (tests/planner/check_module_includes.py) checks every include line against it and the
# table itself for cycles. docs/architecture.md shows the same table.
#
#   base      planner.hpp (Planner, ParamSpec, PlannerInfo), budget.hpp
#   search    Dijkstra, A*, BFS, best-first, Yen's k shortest paths
#   cspace    Minkowski sums, C-obstacle regions and unions, the Voronoi diagram of free
#             space, clearance measures, the cache of preprocessed spaces
#   timing    planning in time: forbidden regions of moving obstacles on a path's
#             (progress, time) plane and the fastest schedule past them
#   cso       visibility roadmap, CSO spaces and planner, rotation slices (SE(2) mode)
#   ep        EP spaces and planner
#   grid      occupancy grids, grid graph and planner
#   ompl      OMPL baselines (FREEWAY_WITH_OMPL)
#   registry  freeway_planner: the registry of every planner (what harness links)
set(FREEWAY_PLANNER_MODULE_TABLE
  "base="
  "search=base"
  "cspace=base,search"
  "timing=base,search"
  "cso=base,search,cspace,timing"
  "ep=base,search,cspace,timing"
  "grid=base,search,cspace,timing"
  "ompl=base,timing"
  "registry=base,search,cspace,timing,cso,ep,grid,ompl")
set(FREEWAY_PLANNER_MODULE_TABLE ${FREEWAY_PLANNER_MODULE_TABLE} PARENT_SCOPE)

# freeway_planner_module(NAME SOURCES...): the target freeway_planner_NAME, linking the
# modules its table row allows (PUBLIC: their headers appear in NAME's headers).
function(freeway_planner_module name)
  set(row "")
  foreach(entry IN LISTS FREEWAY_PLANNER_MODULE_TABLE)
    if(entry MATCHES "^${name}=(.*)$")
      string(REPLACE "," ";" row "${CMAKE_MATCH_1}")
    endif()
  endforeach()
  add_library(freeway_planner_${name} STATIC ${ARGN})
  target_include_directories(freeway_planner_${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${name}/include>
                                                           $<INSTALL_INTERFACE:include>)
  foreach(dep IN LISTS row)
    target_link_libraries(freeway_planner_${name} PUBLIC freeway_planner_${dep})
  endforeach()
endfunction()

add_library(freeway_planner_base STATIC src/budget.cpp src/params.cpp)
target_include_directories(freeway_planner_base PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                       $<INSTALL_INTERFACE:include>)
target_link_libraries(freeway_planner_base PUBLIC freeway_core)

freeway_planner_module(search search/src/search.cpp)
freeway_planner_module(cspace
  cspace/src/minkowski.cpp
  cspace/src/cspace.cpp
  cspace/src/voronoi.cpp
  cspace/src/voronoi_sites.cpp
  cspace/src/clearance.cpp)
target_link_libraries(freeway_planner_cspace PRIVATE PkgConfig::POLYCLIPPING Boost::headers)
freeway_planner_module(timing timing/src/regions.cpp timing/src/schedule.cpp timing/src/plan_in_time.cpp)
freeway_planner_module(cso
  cso/src/roadmap.cpp
  cso/src/roadmap_build.cpp
  cso/src/roadmap_landmarks.cpp
  cso/src/space.cpp
  cso/src/rotation_slices.cpp
  cso/src/se2_shortcut.cpp
  cso/src/cso_planner.cpp)
freeway_planner_module(ep ep/src/ep_space.cpp ep/src/ep_query.cpp ep/src/ep_planner.cpp)
target_link_libraries(freeway_planner_ep PRIVATE PkgConfig::POLYCLIPPING Boost::headers)
freeway_planner_module(grid grid/src/grid.cpp grid/src/spacetime.cpp)

set(registry_links freeway_planner_cso freeway_planner_ep freeway_planner_grid)
if(FREEWAY_WITH_OMPL)
  # OMPL stays private to its module: users reach its planners through the registry.
  freeway_planner_module(ompl ompl/src/ompl_planners.cpp)
  target_include_directories(freeway_planner_ompl SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(freeway_planner_ompl PRIVATE ${OMPL_LIBRARIES})
  list(APPEND registry_links freeway_planner_ompl)
endif()

add_library(freeway_planner STATIC src/registry.cpp)
target_link_libraries(freeway_planner PUBLIC ${registry_links})
if(FREEWAY_WITH_OMPL)
  target_compile_definitions(freeway_planner PRIVATE FREEWAY_WITH_OMPL=1)
else()
  # ompl_planners.hpp declares what the registry calls only with FREEWAY_WITH_OMPL.
  target_include_directories(freeway_planner PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/ompl/include)
endif()
