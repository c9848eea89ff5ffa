# The page of freeway serve in Debian's headless chromium, driven by playwright-core from
# npm (tests/browser/package-lock.json; scripts/deps installs it into node_modules here):
# label "browser", which scripts/sanitize leaves out (chromium and node would run as they
# do here; the server code they reach is what Serve.Api runs under the sanitizers). `run`
# fails with the reason when node, playwright-core or chromium is missing.
add_test(NAME Browser.Geometry
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run --no-browser --test ${CMAKE_CURRENT_SOURCE_DIR}/geometry.test.mjs)
set_tests_properties(Browser.Geometry PROPERTIES LABELS browser ENVIRONMENT "FREEWAY_WEB_DIR=${CMAKE_SOURCE_DIR}/web")
# Screenshots of each step: build/tests/browser/artifacts/.
add_test(NAME Browser.Page
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run ${CMAKE_CURRENT_SOURCE_DIR}/test_page.mjs $<TARGET_FILE:freeway>
          ${FREEWAY_SERVE_SWEEP} ${CMAKE_CURRENT_BINARY_DIR}/artifacts ${FREEWAY_SCENARIO_DIR})
set_tests_properties(Browser.Page PROPERTIES FIXTURES_REQUIRED serve_sweep LABELS browser TIMEOUT 300)
