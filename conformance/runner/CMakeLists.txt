# conformance/runner: runs the corpus (issue 7). The case runner (one test file at one precision against the
# reference) serves both the GoogleTest runner below and `mpshade conform`.
mpshade_add_library(mpshade_conformance_runner
  SOURCES case_evaluation.cpp case_runner.cpp corpus_index.cpp case_report.cpp corpus_run.cpp triage.cpp
  DEPENDS mpshade_metrics mpshade_reference mpshade_render mpshade_testfile mpshade_gl mpshade_image mpshade_support
          nlohmann_json::nlohmann_json)

# One ctest case per test file × precision, discovered when ctest starts (PRE_TEST), so that a new or
# renamed test file needs no re-configure. Labels come from the case name: conformance, conformance.P,
# conformance.quick for the Quick suite.
add_executable(conformance_tests conformance_test_main.cpp)
mpshade_target_defaults(conformance_tests)
target_link_libraries(conformance_tests PRIVATE mpshade_conformance_runner GTest::gtest)
target_compile_definitions(conformance_tests PRIVATE
  MPSHADE_DEFAULT_CORPUS="${PROJECT_SOURCE_DIR}/corpus"
  MPSHADE_DEFAULT_ARTIFACTS="${CMAKE_BINARY_DIR}/conformance-failures")
gtest_discover_tests(conformance_tests
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  TEST_LIST conformance_tests_TESTS
  DISCOVERY_MODE PRE_TEST
  DISCOVERY_TIMEOUT 120)
set(label_script ${CMAKE_CURRENT_BINARY_DIR}/conformance_tests_labels.cmake)
file(WRITE ${label_script} [=[
foreach(case IN LISTS conformance_tests_TESTS)
  set(labels conformance)
  if(case MATCHES "^Quick\\.")
    list(APPEND labels conformance.quick)
  endif()
  if(case MATCHES "/(rgba8|fp16|fp32)$")
    list(APPEND labels conformance.${CMAKE_MATCH_1})
  endif()
  set_tests_properties("${case}" PROPERTIES LABELS "${labels}")
endforeach()
]=])
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${label_script})
