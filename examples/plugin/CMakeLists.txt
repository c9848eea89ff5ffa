# A planner of another project, run in freeway: the plugin libmine.so (loaded with
# `freeway --plugin libmine.so`) and, from the same source, a program that uses freeway
# as a library (plan_with_mine). Build it against an installed freeway:
#
#   cmake --install build --prefix /opt/freeway                     # in freeway's checkout
#   cmake -S examples/plugin -B build-plugin -DCMAKE_PREFIX_PATH=/opt/freeway
#   cmake --build build-plugin
#   /opt/freeway/bin/freeway --plugin build-plugin/libmine.so run scenarios/data/open-space.json --method mine
cmake_minimum_required(VERSION 3.25)
project(freeway_plugin_example VERSION 1.0 LANGUAGES CXX)

find_package(freeway 0.1 REQUIRED)

# The plugin: freeway::plugin gives the planner interface's headers; the functions it
# calls are those of the freeway executable that loads it.
add_library(mine MODULE mine_plugin.cpp mine.cpp)
target_link_libraries(mine PRIVATE freeway::plugin)
target_compile_options(mine PRIVATE -Wall -Wextra)

# The same planner in a program of its own, linking freeway's static libraries.
add_executable(plan_with_mine plan_with_mine.cpp mine.cpp)
target_link_libraries(plan_with_mine PRIVATE freeway::planner freeway::scenarios)
target_compile_options(plan_with_mine PRIVATE -Wall -Wextra)
