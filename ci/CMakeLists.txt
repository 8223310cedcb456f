# Repository hygiene checks that are fast enough for every ./ci/test run.
add_test(NAME ci.format-check COMMAND ${PROJECT_SOURCE_DIR}/ci/format-check WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(ci.format-check PROPERTIES LABELS "lint")
