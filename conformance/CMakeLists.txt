# conformance/: GoogleTest suites (unit tests of every stage, command-line tests, later the corpus run)
# and the metrics library every verdict uses.
add_subdirectory(support)
add_subdirectory(metrics)
add_subdirectory(unit)
add_subdirectory(runner)
add_subdirectory(lint)  # the corpus lint (issue 16), ctest corpus.lint
add_subdirectory(mutation)  # the mutation score (issue 16), labels mutation and nightly
add_subdirectory(hostile)  # adversarial command lines (issue 17), label hostile
add_subdirectory(povray)  # the reference against POV-Ray (issue 8), label refrender.povray
if(MPSHADE_FUZZ)
  add_subdirectory(fuzz)
endif()

# The textures every crosscheck reads, made once per ctest run (crosscheck/make_textures.sh).
set(crosscheck_textures ${CMAKE_CURRENT_BINARY_DIR}/crosscheck-textures)
add_test(NAME crosscheck.textures
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/crosscheck/make_textures.sh ${crosscheck_textures})
set_tests_properties(crosscheck.textures PROPERTIES FIXTURES_SETUP crosscheck_textures
                                                    LABELS "crosscheck;conformance.fp32")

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
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/crosscheck/render_matches_ref.sh --textures ${crosscheck_textures} $<TARGET_FILE:mpshade>
                     ${PROJECT_SOURCE_DIR}/corpus/shaders/${shader}.isl ${geometry} ${extra})
    set_tests_properties(crosscheck.fp32.${name}.${geometry} PROPERTIES LABELS "crosscheck;conformance.fp32"
                                                                     FIXTURES_REQUIRED crosscheck_textures)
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
                     --textures ${crosscheck_textures} $<TARGET_FILE:mpshade> ${PROJECT_SOURCE_DIR}/corpus/shaders/islplus/${name}.islp ${geometry})
    set_tests_properties(crosscheck.fp32.${name}.${geometry} PROPERTIES LABELS "crosscheck;conformance.fp32"
                                                                     FIXTURES_REQUIRED crosscheck_textures)
  endforeach()
endforeach()

# bump_normalize (varying floats, dot, normalize, a relation of a varying float): under a first light down z,
# where the reference's lightVector (light 0's direction) is the compiler's (0, 0, 1, 0); its normal map (made in
# render_matches_ref.sh) has two normals of length 0.72, so the squared length is in [0.5, 1] and normalize's
# shortest-length rule never applies. At fp32 with 1024 entries (core/select/README.md, "isl+ math"):
#   length: sqrt at x ≥ 0.5: interpolation h²/8·|f''| = (3/1023)²/8·0.35 = 4e-7, filtering h·f'/256 = 8e-6;
#           relative to the length 0.72 that is 1.2e-5, and the Newton division adds 1.3e-7: lambert ± 1.2e-5
#   pow(lambert, 32) on [0, 1]: interpolation (1/1023)²/8·992 = 1.2e-4, filtering 32/1023/256 = 1.2e-4,
#           plus lambert's error times the slope 32: 3.8e-4
#   FB = albedo·lambert (≤ 0.7 · 1.2e-5) + pow: 1.2e-4 + 1.2e-4 + 3.8e-4 + 1e-5                       → 6.5e-4
# (measured: 1.5e-7 on the quad, whose texels sit on the two normals, 1.2e-4 on the sphere). A pixel within
# 1.2e-5 of the test lambert > 0.9 could take the other branch (0.034 there); none does in these two images.
foreach(geometry sphere quad)
  add_test(NAME crosscheck.fp32.bump_normalize.${geometry}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/crosscheck/render_matches_ref.sh --bound 6.5e-4
                   --first-light distant:0,0,1:0.9,0.85,0.8 --textures ${crosscheck_textures} $<TARGET_FILE:mpshade>
                   ${PROJECT_SOURCE_DIR}/corpus/shaders/islplus/bump_normalize.islp ${geometry})
  set_tests_properties(crosscheck.fp32.bump_normalize.${geometry} PROPERTIES LABELS "crosscheck;conformance.fp32"
                                                                         FIXTURES_REQUIRED crosscheck_textures)
endforeach()
