# Command-line behaviour tests: each case runs the real mpshade binary.
foreach(case help-lists-subcommands version-names-commit subcommand-help unknown-option-is-usage-error
             unknown-subcommand-is-usage-error no-subcommand-is-usage-error info-reports-gl-and-precisions
             check-valid-shaders-exit-0 check-three-errors-all-reported check-usage-errors-exit-2
             check-missing-file-exit-1 check-dump-ast-shows-data-classes check-dialect-by-extension-and-option
             check-include-directory check-warnings-exit-0 check-dump-folded-and-builtins)
  add_test(NAME cli.${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:mpshade> ${case}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.${case} PROPERTIES LABELS "unit;cli")
endforeach()
