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

# mpshade diff (issue 6): images are made by the script itself with oiiotool.
foreach(case diff-identical-images-give-zero diff-constant-greys-hand-derived diff-png-is-srgb-decoded
             diff-fail-above-gates-on-the-mean diff-nan-in-test-always-fails diff-bad-inputs-exit-1
             diff-bad-options-are-usage-errors diff-heatmap-is-a-magma-png diff-swapping-changes-only-hdr-exposures
             diff-reads-tiff-through-the-module-and-mpshade-does-not-link-openimageio)
  add_test(NAME cli.${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/diff_test.sh $<TARGET_FILE:mpshade> ${case})
  set_tests_properties(cli.${case} PROPERTIES LABELS "unit;cli;metrics")
endforeach()

# mpshade ref (issue 4): the reference interpreter from the command line.
foreach(case ref-constant-shader-is-exact ref-ramp-on-quad-gives-pixel-centres ref-param-and-light-reach-the-shader
             ref-light-shader-sets-colour-and-direction
             ref-png-is-written-beside-the-exr ref-bad-inputs-exit-1-and-leave-nothing ref-usage-errors-exit-2)
  add_test(NAME cli.${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ref_test.sh $<TARGET_FILE:mpshade> ${case}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.${case} PROPERTIES LABELS "unit;cli;refrender")
endforeach()

# mpshade compile and render (issue 5).
foreach(case compile-paper-shaders-match-golden compile-precision-decides-the-clamps compile-explain-shows-ir-and-covers
             compile-uniform-inputs-and-parameters compile-errors-name-the-line compile-lut-size-sets-the-tables
             compile-usage-errors-exit-2 compile-cost-model-time-saves-a-lighting-value-used-twice
             render-constant-colour-exact render-writes-stats-png-and-pass-dumps render-errors-leave-no-output
             render-light-shaders
             render-every-paper-shader-at-every-precision render-frames-report-warm-timing
             render-usage-errors-exit-2)
  add_test(NAME cli.${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compile_render_test.sh $<TARGET_FILE:mpshade> ${case}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.${case} PROPERTIES LABELS "unit;cli")
endforeach()

# mpshade conform and test files given to ref and render (issue 7).
foreach(case conform-passing-corpus-exit-0-with-json-and-junit conform-failing-bound-exit-1-with-images-and-reproduce
             conform-divergence-is-reported-not-failed conform-bad-inputs-exit-1-naming-file-and-option
             conform-workers-give-the-same-results ref-and-render-take-a-test-file
             sweep-writes-cost-and-loss-per-precision conform-a-crashing-case-is-its-own-verdict-and-the-run-goes-on
             conform-timeout-kills-the-case-not-the-run conform-shards-partition-the-run-and-merge-to-it
             conform-baseline-decides-what-is-unexpected compare-runs-lists-fixes-regressions-and-drift
             conform-progress-line-only-on-a-terminal)
  add_test(NAME cli.${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/conform_test.sh $<TARGET_FILE:mpshade> ${case})
  set_tests_properties(cli.${case} PROPERTIES LABELS "unit;cli;runner")
endforeach()

# mpshade perf (issue 13): the pass-count gate, the history, the regression check, the dashboard.
foreach(case perf-check-twenty-percent-slowdown-exit-1-naming-it perf-check-identical-and-two-percent-shift-exit-0
             perf-check-window-and-against perf-compare-two-files-and-too-few-repetitions
             perf-record-malformed-file-stores-nothing perf-record-concurrent-records-all-land
             perf-record-imports-passcount-conform-and-sweep perf-record-newer-schema-is-refused
             perf-passcount-lowered-baseline-exit-1-naming-the-test perf-passcount-drops-pass-new-and-gone-are-reported
             perf-usage-errors-exit-2-with-hint perf-help-for-every-subcommand perf-dashboard-writes-a-self-contained-site)
  add_test(NAME cli.${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/perf_test.sh $<TARGET_FILE:mpshade> ${case}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.${case} PROPERTIES LABELS "unit;cli;perf")
endforeach()
# Headless Chromium takes seconds and depends on the browser: nightly.
add_test(NAME perf.dashboard_in_chromium
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/perf_test.sh $<TARGET_FILE:mpshade> perf-dashboard-draws-every-chart-in-chromium
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(perf.dashboard_in_chromium PROPERTIES LABELS "nightly;perf")
# Pass-list files and mpshade triage (issue 15).
foreach(case compile-o-writes-a-list-render-passes-runs-it compile-o-every-target-renders-as-compiled
             malformed-pass-list-is-an-error-at-its-line-and-column
             triage-edited-blend-blames-the-compiler-and-its-line conform-reports-the-three-oracles-of-every-case
             triage-usage-errors-exit-2)
  add_test(NAME cli.${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/triage_test.sh $<TARGET_FILE:mpshade> ${case}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.${case} PROPERTIES LABELS "unit;cli;runner")
endforeach()
# Eighteen triages (six paper shaders at three precisions) take about half a minute: nightly.
add_test(NAME cli.triage-paper-shaders-hold-at-every-precision
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/triage_test.sh $<TARGET_FILE:mpshade>
                 triage-paper-shaders-hold-at-every-precision
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.triage-paper-shaders-hold-at-every-precision PROPERTIES LABELS "nightly;cli;runner")
# mpshade sweep (issue 20): configurations, folding, the advisor, the report folder, reproducibility, errors.
foreach(case sweep-configurations-fold-and-advise sweep-same-command-same-numbers sweep-usage-errors-exit-2-with-hint
             sweep-input-errors-exit-1-naming-the-input)
  add_test(NAME cli.${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:mpshade> ${case}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.${case} PROPERTIES LABELS "unit;cli;sweep")
endforeach()
# Headless Chromium takes seconds and depends on the browser: nightly.
add_test(NAME sweep.report_in_chromium
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:mpshade> sweep-page-draws-every-chart-in-chromium
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(sweep.report_in_chromium PROPERTIES LABELS "nightly;sweep")
add_test(NAME sweep.report_by_target_in_chromium
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:mpshade> sweep-page-counts-the-cheapest-target
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(sweep.report_by_target_in_chromium PROPERTIES LABELS "nightly;sweep")
# --limits, target glsl's resource budgets (issue 19).
foreach(case limits-usage-errors-exit-2 limits-partition-is-explained limits-node-over-a-limit-is-an-input-error)
  add_test(NAME cli.${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/limits_test.sh $<TARGET_FILE:mpshade> ${case}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.${case} PROPERTIES LABELS "unit;cli")
endforeach()
