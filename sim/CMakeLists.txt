add_library(freeway_sim
  src/box2d_world.cpp
  src/scene.cpp
  src/reference.cpp
  src/execute.cpp)
target_include_directories(freeway_sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:include>)
# Box2D stays behind sim's interface: PRIVATE, so no other module sees its headers.
target_link_libraries(freeway_sim PUBLIC freeway_core PRIVATE box2d::box2d)
