mpshade_add_gtest(corpus_lint_tests
  SOURCES corpus_lint_test.cpp
  DEPENDS mpshade_corpus_lint_rules
  LABELS "unit;lint")
