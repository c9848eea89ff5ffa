add_executable(freeway main.cpp)
target_link_libraries(freeway PRIVATE freeway_harness freeway_serve CLI11::CLI11)
target_compile_definitions(freeway PRIVATE FREEWAY_VERSION="${PROJECT_VERSION}")
# Planner plugins (freeway --plugin FILE) call the functions of the executable that loads
# them (core's, the planner interface's): export its symbols.
set_target_properties(freeway PROPERTIES ENABLE_EXPORTS ON)
