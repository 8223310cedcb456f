mpshade_add_gtest(reports_tests
  SOURCES precision_sweep_test.cpp sweep_advisor_test.cpp
  DEPENDS mpshade_reports
  LABELS "unit;reports")
