add_library(freeway_render
  src/image.cpp
  src/canvas.cpp
  src/compose.cpp
  src/frame.cpp
  src/osmesa_backend.cpp
  src/renderer.cpp
  src/video.cpp)
target_include_directories(freeway_render PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:include>)
# OpenGL and stb stay behind render's interface.
target_link_libraries(freeway_render PUBLIC freeway_core PRIVATE PkgConfig::OSMESA stb Threads::Threads)
