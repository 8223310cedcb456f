mpshade_add_gtest(runner_tests
  SOURCES case_evaluation_test.cpp corpus_index_test.cpp supervised_run_test.cpp run_tools_test.cpp
  DEPENDS mpshade_conformance_runner
  LABELS "unit;runner")
mpshade_add_gtest(runner_oracle_tests
  SOURCES fault_injection_test.cpp
  DEPENDS mpshade_conformance_runner
  LABELS "unit;runner;gl")
