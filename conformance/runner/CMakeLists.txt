# conformance/runner: runs the corpus. The case runner (one test file at one precision against the
# reference) runs in the supervised worker processes of `mpshade conform` and `mpshade sweep`.
mpshade_add_library(mpshade_conformance_runner
  SOURCES case_evaluation.cpp case_runner.cpp corpus_index.cpp case_report.cpp corpus_run.cpp supervised_run.cpp
          baseline.cpp shard.cpp run_comparison.cpp triage.cpp
  DEPENDS mpshade_metrics mpshade_reference mpshade_render mpshade_testfile mpshade_gl mpshade_image mpshade_support
          nlohmann_json::nlohmann_json)

# The corpus under ctest: a few dozen batches, each one `mpshade conform` process running a category at one
# precision (large categories split into shards of about 250 tests, so that `ctest -j2` stays balanced), each
# writing per-case JUnit and JSON into build/conformance-results/. A test file added to an existing
# category needs no re-configure (the batch's filter picks it up); a new category folder re-globs at the next
# build. Labels: conformance, conformance.<precision>, conformance.<category>; conformance.quick for the
# three quick batches (the tests marked `quick: yes`, at each precision). One case:
#   build/bin/mpshade conform --filter '^language/add_beyond_one/fp16$'
# With GTEST_TOTAL_SHARDS and GTEST_SHARD_INDEX set (one machine of N), every batch runs only that machine's
# part of its tests.
set(corpus_root ${PROJECT_SOURCE_DIR}/corpus)
set(results_dir ${CMAKE_BINARY_DIR}/conformance-results)
add_test(NAME conformance.results-folder COMMAND ${CMAKE_COMMAND} -E make_directory ${results_dir})
set_tests_properties(conformance.results-folder PROPERTIES FIXTURES_SETUP conformance_results
                                                           LABELS "conformance;conformance.quick")
file(GLOB corpus_folders LIST_DIRECTORIES true CONFIGURE_DEPENDS ${corpus_root}/*)
foreach(folder IN LISTS corpus_folders)
  if(NOT IS_DIRECTORY ${folder})
    continue()
  endif()
  file(GLOB_RECURSE category_tests CONFIGURE_DEPENDS ${folder}/*.shader_test)
  list(LENGTH category_tests test_count)
  if(test_count EQUAL 0)
    continue()
  endif()
  get_filename_component(category ${folder} NAME)
  math(EXPR shard_count "(${test_count} + 249) / 250")
  foreach(precision rgba8 fp16 fp32)
    foreach(shard RANGE 1 ${shard_count})
      set(name conformance.${category}.${precision})
      set(shard_arguments)
      if(shard_count GREATER 1)
        set(name ${name}.${shard})
        set(shard_arguments --shard ${shard}/${shard_count})
      endif()
      add_test(NAME ${name}
               COMMAND mpshade conform --corpus ${corpus_root} --precision ${precision}
                       --filter "^${category}/" ${shard_arguments} -j1 --timeout 120
                       --junit ${results_dir}/${name}.xml --json ${results_dir}/${name}.json
                       --artifacts ${CMAKE_BINARY_DIR}/conformance-failures
               WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
      set_tests_properties(${name} PROPERTIES LABELS
                                              "conformance;conformance.${precision};conformance.${category};conformance.gl12.${precision}"
                                              FIXTURES_REQUIRED conformance_results)
    endforeach()
  endforeach()
endforeach()
# The quick batches repeat cases that the category batches above run, so ./ci/test leaves them out (they carry
# the nightly label, which the default test preset excludes); `ctest --test-dir build -L conformance.quick`
# runs them alone for a fast check while working.
foreach(precision rgba8 fp16 fp32)
  add_test(NAME conformance.quick.${precision}
           COMMAND mpshade conform --corpus ${corpus_root} --precision ${precision} --quick -j1 --timeout 120
                   --junit ${results_dir}/conformance.quick.${precision}.xml
                   --json ${results_dir}/conformance.quick.${precision}.json
                   --artifacts ${CMAKE_BINARY_DIR}/conformance-failures
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(conformance.quick.${precision} PROPERTIES LABELS "conformance.quick;nightly"
                                                                FIXTURES_REQUIRED conformance_results)
endforeach()
# The other targets: every case at every precision, in 4 shards a precision. On glsl each case compiles its own
# GLSL program (llvmpipe's JIT, tens of milliseconds), so a whole run takes minutes: the batches are nightly, and
# ./ci/test runs the quick tests on each target (conformance.<target>.quick.<precision>).
foreach(target glsl combiners)
  foreach(precision rgba8 fp16 fp32)
    foreach(shard RANGE 1 4)
      set(name conformance.${target}.${precision}.${shard})
      add_test(NAME ${name}
               COMMAND mpshade conform --corpus ${corpus_root} --target ${target} --precision ${precision}
                       --shard ${shard}/4 -j1 --timeout 120 --junit ${results_dir}/${name}.xml
                       --json ${results_dir}/${name}.json --artifacts ${CMAKE_BINARY_DIR}/conformance-failures
               WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
      set_tests_properties(${name} PROPERTIES LABELS "conformance.${target};conformance.${target}.${precision};nightly"
                                              FIXTURES_REQUIRED conformance_results)
    endforeach()
    set(name conformance.${target}.quick.${precision})
    add_test(NAME ${name}
             COMMAND mpshade conform --corpus ${corpus_root} --target ${target} --precision ${precision} --quick -j1
                     --timeout 120 --junit ${results_dir}/${name}.xml --json ${results_dir}/${name}.json
                     --artifacts ${CMAKE_BINARY_DIR}/conformance-failures
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(${name} PROPERTIES LABELS "conformance;conformance.${target};conformance.${target}.quick"
                                            FIXTURES_REQUIRED conformance_results)
  endforeach()
endforeach()
# Target glsl under ARB_fragment_program-era limits (issue 19, --limits): the categories the limits partition most
# (published, lights, varying_floats, at instructions=20, textures=2, temporaries=4: 80 cases a precision), at
# every precision, a few seconds each; and a tight budget (instructions=6, textures=2, temporaries=3) over the
# control flow, language and extremes tests, where most varying conditionals and loops are split under stencil
# bits (core/select/README.md, "glsl limits"): 1191 cases a precision, about 14 s each.
foreach(precision rgba8 fp16 fp32)
  set(name conformance.glsl_limits.${precision})
  add_test(NAME ${name}
           COMMAND mpshade conform --corpus ${corpus_root} --target glsl --limits instructions=20,textures=2,temporaries=4
                   --precision ${precision} --filter "^(published|lights|varying_floats)/"
                   -j1 --timeout 120 --junit ${results_dir}/${name}.xml --json ${results_dir}/${name}.json
                   --artifacts ${CMAKE_BINARY_DIR}/conformance-failures
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES LABELS "conformance;conformance.glsl;conformance.glsl_limits"
                                          FIXTURES_REQUIRED conformance_results)
  set(name conformance.glsl_limits_tight.${precision})
  add_test(NAME ${name}
           COMMAND mpshade conform --corpus ${corpus_root} --target glsl --limits instructions=6,textures=2,temporaries=3
                   --precision ${precision} --filter "^(control|language|extremes)/"
                   -j1 --timeout 120 --junit ${results_dir}/${name}.xml --json ${results_dir}/${name}.json
                   --artifacts ${CMAKE_BINARY_DIR}/conformance-failures
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES LABELS "conformance;conformance.glsl;conformance.glsl_limits"
                                          FIXTURES_REQUIRED conformance_results)
endforeach()
