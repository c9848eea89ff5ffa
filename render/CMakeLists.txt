add_library(freeway_render
  src/image.cpp
  src/canvas.cpp
  src/compose.cpp
  src/frame.cpp
  src/osmesa_backend.cpp
  src/renderer.cpp
  src/video.cpp)
target_include_directories(freeway_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# OpenGL and stb stay behind render's interface.
target_link_libraries(freeway_render PUBLIC freeway_core PRIVATE PkgConfig::OSMESA stb Threads::Threads)
