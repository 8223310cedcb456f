mpshade_add_gtest(gl_tests
  SOURCES osmesa_smoke_test.cpp format_probe_test.cpp
  DEPENDS mpshade_gl mpshade_test_support
  LABELS "unit;gl")
