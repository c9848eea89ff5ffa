add_library(freeway_core
  src/predicates.cpp
  src/segment.cpp
  src/polygon.cpp
  src/decomposition.cpp
  src/distance.cpp
  src/scenario.cpp
  src/moving.cpp
  src/plan.cpp
  src/motion_check.cpp
  src/moving_check.cpp
  src/pieces.cpp
  src/clearance.cpp
  src/options.cpp
  src/fd_io.cpp)
target_include_directories(freeway_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                               $<INSTALL_INTERFACE:include>)
