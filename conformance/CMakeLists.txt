# conformance/: GoogleTest suites (unit tests of every stage, command-line tests, later the corpus run)
# and the metrics library every verdict uses.
add_subdirectory(support)
add_subdirectory(metrics)
add_subdirectory(unit)
add_subdirectory(runner)
add_subdirectory(povray)  # the reference against POV-Ray (issue 8), label refrender.povray
if(MPSHADE_FUZZ)
  add_subdirectory(fuzz)
endif()

# The compiler against the reference (issue 5): every isl surface shader of the seed papers and the
# specification, rendered at fp32 on GL, matches the fp64 reference to 1e-4 max abs.
foreach(geometry sphere quad)
  foreach(shader spec/shadertest paper/marble paper/celtic paper/toon paper/shiprockrot paper/bump)
    set(extra)
    if(shader STREQUAL "paper/bump")
      set(extra --param b=celtic --param tx=silk)  # bump's texture parameters default to ""
    endif()
    get_filename_component(name ${shader} NAME)
    add_test(NAME crosscheck.fp32.${name}.${geometry}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/crosscheck/render_matches_ref.sh $<TARGET_FILE:mpshade>
                     ${PROJECT_SOURCE_DIR}/corpus/shaders/${shader}.isl ${geometry} ${extra})
    set_tests_properties(crosscheck.fp32.${name}.${geometry} PROPERTIES LABELS "crosscheck;conformance.fp32")
  endforeach()
endforeach()

# isl+ shaders whose math goes through lookup tables (issue 5): at fp32 on both geometries within 1e-4 plus
# the documented table error (core/select/README.md, "isl+ math", 1024 entries) times the largest factor the
# value is multiplied by afterwards (diffuse() here sums to at most 1.3 per channel):
#   gamma_lit    pow(x, 2.2) on [0, 1]: 9.0e-6 · 1.3                                          → 1.2e-4
#   sine_bands   sin on [0, 2π]: 2.9e-5 · 0.5 · 1.3                                           → 1.2e-4
#   soft_divide  1/x on [0.5, 1] with the Newton step: 1.3e-6 · 0.45 · 1.3                    → 1.01e-4
#   tone_curve   smoothstep 1.2e-5 · 1.36 (exp's slope after it) + exp on [-1, 1] 2.3e-5 · 0.25
#                + log on [0.05, 1] 1.2e-4 · 0.1, all · 1.3                                    → 1.5e-4
foreach(geometry sphere quad)
  foreach(entry gamma_lit:1.2e-4 sine_bands:1.2e-4 soft_divide:1.01e-4 tone_curve:1.5e-4)
    string(REPLACE ":" ";" parts ${entry})
    list(GET parts 0 name)
    list(GET parts 1 bound)
    add_test(NAME crosscheck.fp32.${name}.${geometry}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/crosscheck/render_matches_ref.sh --bound ${bound}
                     $<TARGET_FILE:mpshade> ${PROJECT_SOURCE_DIR}/corpus/shaders/islplus/${name}.islp ${geometry})
    set_tests_properties(crosscheck.fp32.${name}.${geometry} PROPERTIES LABELS "crosscheck;conformance.fp32")
  endforeach()
endforeach()
