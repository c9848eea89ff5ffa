# libFuzzer targets (clang; FREEWAY_BUILD_FUZZ=ON, see docs/testing.md). Each target has a
# seed corpus in corpus/<target>/ and the inputs that once broke it in regressions/<target>/;
# the CTest test <target>_inputs runs every one of them once.
function(freeway_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARGN})
  if(FREEWAY_BUILD_TESTS)
    file(GLOB inputs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}/*
                                       ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}/*)
    add_test(NAME ${name}_inputs COMMAND ${name} -runs=0 ${inputs})
  endif()
endfunction()

freeway_fuzz_target(fuzz_scenario freeway_scenarios freeway_core)
freeway_fuzz_target(fuzz_sweep freeway_scenarios freeway_core)
freeway_fuzz_target(fuzz_movingai_map freeway_scenarios freeway_core)
freeway_fuzz_target(fuzz_movingai_scen freeway_scenarios freeway_core)
freeway_fuzz_target(fuzz_minkowski freeway_planner freeway_core)
freeway_fuzz_target(fuzz_plan freeway_planner freeway_core)
freeway_fuzz_target(fuzz_plan_file freeway_scenarios freeway_core)
