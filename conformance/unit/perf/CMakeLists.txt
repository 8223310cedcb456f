mpshade_add_gtest(perf_tests
  SOURCES mann_whitney_test.cpp regression_check_test.cpp run_inputs_test.cpp pass_count_gate_test.cpp
          history_database_test.cpp
  DEPENDS mpshade_perf SQLite::SQLite3
  LABELS "unit;perf")
