# Command-line behaviour tests: each case runs the real mpshade binary.
foreach(case help-lists-subcommands version-names-commit subcommand-help unknown-option-is-usage-error
             unknown-subcommand-is-usage-error no-subcommand-is-usage-error info-reports-gl-and-precisions)
  add_test(NAME cli.${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:mpshade> ${case})
  set_tests_properties(cli.${case} PROPERTIES LABELS "unit;cli")
endforeach()
