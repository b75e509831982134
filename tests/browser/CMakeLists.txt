# Real-browser tests of the viewer page and the report: node's test runner
# drives the system Chromium through playwright-core (tests/browser/
# package.json, installed by `make deps` / .ci/run with `npm ci`). Skipped
# with a message (CTest SKIP_RETURN_CODE 77) when node, Chromium or
# playwright-core is missing outside CI; under CI=true that is a failure.
find_program(MOTIONSIM_NODE NAMES node nodejs)
set(browser_artefacts ${PROJECT_BINARY_DIR}/browser-artefacts)
foreach(name viewer viewer_bcu viewer_framing report library)
  set(test_name browser_${name})
  if(MOTIONSIM_NODE)
    add_test(NAME ${test_name}
             COMMAND ${MOTIONSIM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/run_browser_tests.mjs ${name}.test.mjs
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  else()
    # Without node the test still runs, to skip (or fail under CI) with a message.
    add_test(NAME ${test_name}
             COMMAND sh -c "if [ \"$CI\" = true ]; then echo 'FAILED: CI=true but node is missing'; exit 1; fi; echo 'SKIPPED: browser tests need node (Debian package nodejs)'; exit 77")
  endif()
  set_tests_properties(${test_name} PROPERTIES
    LABELS browser
    SKIP_RETURN_CODE 77
    TIMEOUT 300
    RUN_SERIAL TRUE  # the viewer's playback-rate check wants the machine to itself
    ENVIRONMENT "MOTIONSIM_CLI=$<TARGET_FILE:motionsim_cli>;MOTIONSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};MOTIONSIM_ARTEFACTS=${browser_artefacts}")
endforeach()
