# conformance/: GoogleTest suites (unit tests of every stage, command-line tests, later the corpus run)
# and the metrics library every verdict uses.
add_subdirectory(support)
add_subdirectory(metrics)
add_subdirectory(unit)
add_subdirectory(runner)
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
