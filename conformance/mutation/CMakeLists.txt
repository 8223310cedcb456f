# conformance/mutation: the mutation score of the corpus (issue 16): single mutants of the gl12 rule table and of
# the executor's GL state, run through the conformance runner; the kill table per precision and category.
mpshade_add_library(mpshade_mutation_harness
  SOURCES mutation.cpp mutation_run.cpp
  DEPENDS mpshade_conformance_runner mpshade_select mpshade_gl nlohmann_json::nlohmann_json)

add_executable(mpshade_mutation mutation_main.cpp)
mpshade_target_defaults(mpshade_mutation)
target_link_libraries(mpshade_mutation PRIVATE mpshade_mutation_harness CLI11::CLI11)

# The whole corpus's mutation score, required to be at least 95 % at every precision (issue 16). Nightly: about 15 minutes
# on this shared 2-core machine (15 min 2 s at load 4.5; corpus/README.md, "Mutation score").
add_test(NAME mutation.score
         COMMAND mpshade_mutation --corpus ${PROJECT_SOURCE_DIR}/corpus -j2
                 --markdown ${CMAKE_BINARY_DIR}/mutation_kill_table.md --json ${CMAKE_BINARY_DIR}/mutation_kill_table.json --require-score 0.95)
set_tests_properties(mutation.score PROPERTIES LABELS "mutation;nightly" TIMEOUT 14400)

# Usage errors: a bad regex is exit 2 naming the option, with a hint; a folder as --json is refused before any work.
add_test(NAME mutation.cli-bad-regex-is-a-usage-error
         COMMAND bash -c "out=$(\"$0\" --mutants '[' 2>&1); status=$?; [ $status -eq 2 ] && grep -q -- \"--mutants '\\\\['\" <<<\"$out\" && grep -q '^hint:' <<<\"$out\""
                 $<TARGET_FILE:mpshade_mutation>)
add_test(NAME mutation.cli-folder-as-output-is-refused
         COMMAND bash -c "out=$(\"$0\" --json /tmp 2>&1); [ $? -eq 2 ] && grep -q -- \"--json '/tmp': exists and is a folder\" <<<\"$out\""
                 $<TARGET_FILE:mpshade_mutation>)
set_tests_properties(mutation.cli-bad-regex-is-a-usage-error mutation.cli-folder-as-output-is-refused
                     PROPERTIES LABELS "unit;mutation.fast")
