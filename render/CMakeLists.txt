# OpenGL backends: OSMesa (Mesa 25.1 removed it) and EGL without a window system, both
# built when present, chosen at run time (FREEWAY_GL=egl|osmesa; OSMesa first by default).
pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
pkg_check_modules(EGL IMPORTED_TARGET egl)
option(FREEWAY_WITH_OSMESA "Build the OSMesa rendering backend (libosmesa6-dev)" ${OSMESA_FOUND})
option(FREEWAY_WITH_EGL "Build the EGL rendering backend (libegl-dev, libegl-mesa0)" ${EGL_FOUND})
if(FREEWAY_WITH_OSMESA AND NOT OSMESA_FOUND)
  message(FATAL_ERROR "FREEWAY_WITH_OSMESA is ON but osmesa was not found: install libosmesa6-dev")
endif()
if(FREEWAY_WITH_EGL AND NOT EGL_FOUND)
  message(FATAL_ERROR "FREEWAY_WITH_EGL is ON but egl was not found: install libegl-dev")
endif()
if(NOT FREEWAY_WITH_OSMESA AND NOT FREEWAY_WITH_EGL)
  message(FATAL_ERROR "no OpenGL backend: install libegl-dev and libegl-mesa0 (or libosmesa6-dev)")
endif()

add_library(freeway_render
  src/image.cpp
  src/canvas.cpp
  src/compose.cpp
  src/frame.cpp
  src/gl_backend.cpp
  src/outlines.cpp
  src/renderer.cpp
  src/video.cpp)
target_include_directories(freeway_render PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:include>)
# OpenGL, Clipper and stb stay behind render's interface.
target_link_libraries(freeway_render PUBLIC freeway_core PRIVATE PkgConfig::POLYCLIPPING stb Threads::Threads)
if(FREEWAY_WITH_OSMESA)
  target_sources(freeway_render PRIVATE src/osmesa_backend.cpp)
  target_compile_definitions(freeway_render PRIVATE FREEWAY_HAVE_OSMESA=1)
  target_link_libraries(freeway_render PRIVATE PkgConfig::OSMESA)
  message(STATUS "Rendering backend: OSMesa ${OSMESA_VERSION}")
endif()
if(FREEWAY_WITH_EGL)
  target_sources(freeway_render PRIVATE src/egl_backend.cpp)
  target_compile_definitions(freeway_render PRIVATE FREEWAY_HAVE_EGL=1)
  target_link_libraries(freeway_render PRIVATE PkgConfig::EGL)
  message(STATUS "Rendering backend: EGL ${EGL_VERSION}")
endif()
