add_executable(freeway main.cpp)
target_link_libraries(freeway PRIVATE freeway_harness CLI11::CLI11)
target_compile_definitions(freeway PRIVATE FREEWAY_VERSION="${PROJECT_VERSION}")
