# freeway serve (docs/serve.md) against the real server on a loopback port, label "serve".
# Serve.Sweep runs tests/serve/sweep.json (a small part of the demo sweep) into the build
# folder: the sweep folder that the API and browser tests serve.
set(FREEWAY_SERVE_SWEEP ${CMAKE_CURRENT_BINARY_DIR}/serve-demo CACHE INTERNAL "")
add_test(NAME Serve.Sweep
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/make_sweep.py $<TARGET_FILE:freeway>
          ${CMAKE_CURRENT_SOURCE_DIR}/sweep.json ${FREEWAY_SERVE_SWEEP})
set_tests_properties(Serve.Sweep PROPERTIES FIXTURES_SETUP serve_sweep LABELS serve TIMEOUT 300)
add_test(NAME Serve.Api
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_api.py $<TARGET_FILE:freeway>
          ${FREEWAY_SCENARIO_DIR} ${CMAKE_SOURCE_DIR}/tests/fixtures ${FREEWAY_SERVE_SWEEP}
          ${CMAKE_CURRENT_BINARY_DIR}/api)
set_tests_properties(Serve.Api PROPERTIES FIXTURES_REQUIRED serve_sweep LABELS serve TIMEOUT 600)
