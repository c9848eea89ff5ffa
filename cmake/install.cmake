# Installation (cmake --install): the public headers, the module libraries, the freeway
# executable, a CMake package (find_package(freeway) gives freeway::core, freeway::planner,
# freeway::sim, freeway::render, freeway::scenarios, freeway::harness and freeway::plugin)
# and a pkg-config file (freeway.pc). docs/library.md says how to use them.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# freeway::plugin: the headers a planner plugin compiles against (freeway/planner/plugin.hpp
# and what it includes). A plugin links no freeway library: the functions it calls are
# those of the freeway executable that loads it (ENABLE_EXPORTS in apps/).
add_library(freeway_plugin INTERFACE)
target_include_directories(freeway_plugin INTERFACE
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/core/include>
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/planner/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(freeway_plugin INTERFACE cxx_std_20)

# The headers are C++20: every user of freeway::core compiles as such.
target_compile_features(freeway_core PUBLIC cxx_std_20)

set(freeway_planner_modules search cspace timing cso ep grid)
if(FREEWAY_WITH_OMPL)
  list(APPEND freeway_planner_modules ompl)
endif()
set(freeway_installed_libraries freeway_core freeway_planner_base)
foreach(module IN LISTS freeway_planner_modules)
  list(APPEND freeway_installed_libraries freeway_planner_${module})
  set_target_properties(freeway_planner_${module} PROPERTIES EXPORT_NAME planner_${module})
endforeach()
list(APPEND freeway_installed_libraries freeway_planner freeway_sim freeway_render freeway_scenarios freeway_harness)
foreach(target IN LISTS freeway_installed_libraries)
  string(REGEX REPLACE "^freeway_" "" export_name ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
endforeach()
set_target_properties(freeway_plugin PROPERTIES EXPORT_NAME plugin)

install(TARGETS ${freeway_installed_libraries} freeway_plugin freeway
  EXPORT freewayTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# Headers: every module's include/ folder; the planner's test baselines (testing/) are not
# part of the interface.
foreach(dir core/include planner/include sim/include render/include scenarios/include harness/include)
  install(DIRECTORY ${CMAKE_SOURCE_DIR}/${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
foreach(module IN LISTS freeway_planner_modules)
  install(DIRECTORY ${CMAKE_SOURCE_DIR}/planner/${module}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          PATTERN testing EXCLUDE)
endforeach()

set(freeway_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/freeway)
install(EXPORT freewayTargets NAMESPACE freeway:: DESTINATION ${freeway_cmake_dir})
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/freewayConfig.cmake.in
  ${CMAKE_BINARY_DIR}/freewayConfig.cmake INSTALL_DESTINATION ${freeway_cmake_dir})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/freewayConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/freewayConfig.cmake ${CMAKE_BINARY_DIR}/freewayConfigVersion.cmake
  DESTINATION ${freeway_cmake_dir})

# pkg-config: the static libraries in link order, then what they need.
set(freeway_pc_libs "-lfreeway_harness -lfreeway_render -lfreeway_sim -lfreeway_planner")
if(FREEWAY_WITH_OMPL)
  string(APPEND freeway_pc_libs " -lfreeway_planner_ompl")
endif()
string(APPEND freeway_pc_libs " -lfreeway_planner_cso -lfreeway_planner_ep -lfreeway_planner_grid")
string(APPEND freeway_pc_libs " -lfreeway_planner_timing -lfreeway_planner_cspace -lfreeway_planner_search -lfreeway_planner_base")
string(APPEND freeway_pc_libs " -lfreeway_scenarios -lfreeway_core -lbox2d -lstb")
if(FREEWAY_WITH_OMPL)
  string(APPEND freeway_pc_libs " ${FREEWAY_OMPL_LIBRARY}")
endif()
string(APPEND freeway_pc_libs " -pthread")
# The file finds its prefix from its own folder, so the installed tree can move.
set(freeway_pc_prefix "\${pcfiledir}")
string(REPLACE "/" ";" freeway_pc_parts "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
foreach(part IN LISTS freeway_pc_parts)
  string(APPEND freeway_pc_prefix "/..")
endforeach()
configure_file(${CMAKE_SOURCE_DIR}/cmake/freeway.pc.in ${CMAKE_BINARY_DIR}/freeway.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/freeway.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
