mpshade_add_gtest(runner_tests
  SOURCES case_evaluation_test.cpp corpus_index_test.cpp supervised_run_test.cpp run_tools_test.cpp
  DEPENDS mpshade_conformance_runner
  LABELS "unit;runner")
mpshade_add_gtest(runner_oracle_tests
  SOURCES fault_injection_test.cpp
  DEPENDS mpshade_conformance_runner
  LABELS "unit;runner;gl")
# The reference with ray-cast surface samples against the G-buffer one over the whole corpus, per geometry
# (issue 15): it shades every test twice, so it is nightly.
mpshade_add_gtest(ray_cast_agreement_tests
  SOURCES ray_cast_agreement_test.cpp
  DEPENDS mpshade_conformance_runner
  LABELS "nightly;runner;gl")
