# The seeded corpus generator (corpus/README.md, "Regenerating"): one source file per category.
add_executable(mpshade_corpus_generator
  corpus_generator.cpp corpus_case.cpp language.cpp control.cpp lighting.cpp random_programs.cpp extremes.cpp
  stress.cpp force_check.cpp)
mpshade_target_defaults(mpshade_corpus_generator)
target_link_libraries(mpshade_corpus_generator PRIVATE mpshade_lang mpshade_testfile mpshade_support mpshade_corpus_lint_rules
                                                       mpshade_conformance_runner mpshade_reference mpshade_gl)

# The committed output must be what the generator writes today.
add_test(NAME corpus.generated-files-are-current
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/generated_files_are_current.sh $<TARGET_FILE:mpshade_corpus_generator>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(corpus.generated-files-are-current PROPERTIES LABELS "unit;corpus")
