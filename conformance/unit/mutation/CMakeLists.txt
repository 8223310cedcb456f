mpshade_add_gtest(mutation_harness_tests
  SOURCES mutation_test.cpp
  DEPENDS mpshade_mutation_harness
  LABELS "unit;mutation.fast")
