# conformance/lint: the corpus lint (issue 16): can every test of the corpus fail? Rules in corpus_lint.h and
# corpus/README.md ("The corpus lint"); its own tests are in conformance/unit/lint.
mpshade_add_library(mpshade_corpus_lint_rules
  SOURCES corpus_lint.cpp
  DEPENDS mpshade_conformance_runner mpshade_metrics mpshade_testfile mpshade_image)

add_executable(mpshade_corpus_lint corpus_lint_main.cpp)
mpshade_target_defaults(mpshade_corpus_lint)
target_link_libraries(mpshade_corpus_lint PRIVATE mpshade_corpus_lint_rules mpshade_conformance_runner CLI11::CLI11)

# The whole corpus: every reference rendered once (fp64, on the GL G-buffer) and judged, and the findings oracle
# (b) may settle run once more with an executor that draws nothing. About 50 s as ctest on this machine (2156 tests); the
# corpus passes it (0 errors), so it is part of the default suite: a test without force fails ./ci/test.
add_test(NAME corpus.lint COMMAND mpshade_corpus_lint ${PROJECT_SOURCE_DIR}/corpus)
set_tests_properties(corpus.lint PROPERTIES LABELS "corpus;lint")

# Oracle (b)'s settlement of null-result and bound-less divergence findings, on two hand-made tests (about 1 s).
add_test(NAME corpus_lint.settle-by-oracle-b
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/settle_by_oracle_b_test.sh $<TARGET_FILE:mpshade_corpus_lint>
                 ${CMAKE_CURRENT_SOURCE_DIR}/testdata)
set_tests_properties(corpus_lint.settle-by-oracle-b PROPERTIES LABELS "unit;lint")
