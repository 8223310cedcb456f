# Unit tests of the ISL front end (core/lang): golden diagnostics, the seed corpus, each stage, the
# embedded API round trip, bad input.
mpshade_add_gtest(lang_tests
  SOURCES
    test_support.cpp diagnostics_golden_test.cpp corpus_test.cpp lexer_test.cpp preprocessor_test.cpp
    parser_test.cpp checker_test.cpp fold_test.cpp builtins_test.cpp builtins_independent_test.cpp embedded_test.cpp
    bad_input_test.cpp
  DEPENDS mpshade_lang
  LABELS "unit;lang")
