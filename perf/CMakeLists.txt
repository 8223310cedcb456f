# perf/: Google Benchmark suites (see README.md). Benchmarks land in build/bin and are not run by ./ci/test;
# each has a short "nightly"-labelled ctest so that the nightly run keeps them working.

# The perf tracking library behind `mpshade perf`: pass-count gate, history, regression check, dashboard.
set(dashboard_asset_files ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/index.html ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/dashboard.js
                          ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/dashboard.css ${PROJECT_SOURCE_DIR}/reports/page/page_common.js
                          ${PROJECT_SOURCE_DIR}/reports/page/page_common.css)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/dashboard_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/dashboard_assets.cpp
          "-DASSETS=index.html|${CMAKE_CURRENT_SOURCE_DIR}/dashboard/index.html|dashboard.js|${CMAKE_CURRENT_SOURCE_DIR}/dashboard/dashboard.js|dashboard.css|${CMAKE_CURRENT_SOURCE_DIR}/dashboard/dashboard.css|page_common.js|${PROJECT_SOURCE_DIR}/reports/page/page_common.js|page_common.css|${PROJECT_SOURCE_DIR}/reports/page/page_common.css"
          -DHEADER=perf/dashboard.h -DNAMESPACE=mpshade::perf -DTYPE=DashboardAsset -DFUNCTION=dashboard_assets
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_text_files.cmake
  DEPENDS ${dashboard_asset_files} ${PROJECT_SOURCE_DIR}/cmake/embed_text_files.cmake
  COMMENT "Embedding the perf dashboard's page, script and styles"
  VERBATIM)
mpshade_add_library(mpshade_perf
  SOURCES mann_whitney.cpp run_inputs.cpp pass_count_gate.cpp partition_gap.cpp history_database.cpp regression_check.cpp
          dashboard.cpp
          ${CMAKE_CURRENT_BINARY_DIR}/dashboard_assets.cpp
  DEPENDS mpshade_support nlohmann_json::nlohmann_json
  PRIVATE_DEPENDS mpshade_render mpshade_testfile mpshade_conformance_runner mpshade_reports SQLite::SQLite3 fmt::fmt)

# The pass-count gate (issue 13): deterministic, a few seconds, so part of ./ci/test.
add_test(NAME perf.passcount
         COMMAND mpshade perf passcount --corpus corpus --baseline perf/baselines/passcounts.txt
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(perf.passcount PROPERTIES LABELS "unit;perf")
# The partition gap of target glsl under --limits (issue 19): compiles the whole corpus (about 30 s), so nightly.
add_test(NAME perf.partition_gap
         COMMAND mpshade perf partition --corpus corpus --limits instructions=20,textures=2,temporaries=4
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(perf.partition_gap PROPERTIES LABELS "perf;nightly")
add_executable(flip_benchmark flip_benchmark.cpp)
mpshade_target_defaults(flip_benchmark)
target_link_libraries(flip_benchmark PRIVATE mpshade_metrics benchmark::benchmark)
add_test(NAME perf.flip_benchmark COMMAND flip_benchmark --benchmark_min_time=0.01)
set_tests_properties(perf.flip_benchmark PROPERTIES LABELS "nightly;perf")

# What the GL benchmarks share: one-kind pass programs, the bare-OpenGL reference frames, corpus tests
# loaded and compiled.
mpshade_add_library(mpshade_perf_support
  SOURCES benchmark_main.cpp pass_programs.cpp bare_gl.cpp corpus_cases.cpp
  DEPENDS mpshade_render mpshade_testfile mpshade_gl mpshade_scene mpshade_support benchmark::benchmark)
target_compile_definitions(mpshade_perf_support PRIVATE MPSHADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(pass_kind_benchmark pass_kind_benchmark.cpp)
mpshade_target_defaults(pass_kind_benchmark)
target_link_libraries(pass_kind_benchmark PRIVATE mpshade_perf_support mpshade_gl benchmark::benchmark)
add_test(NAME perf.pass_kind_benchmark COMMAND pass_kind_benchmark --benchmark_min_time=0.01)
set_tests_properties(perf.pass_kind_benchmark PROPERTIES LABELS "nightly;perf")

add_executable(interpreter_benchmark interpreter_benchmark.cpp)
mpshade_target_defaults(interpreter_benchmark)
target_link_libraries(interpreter_benchmark PRIVATE mpshade_reference mpshade_lang mpshade_textures benchmark::benchmark)
add_test(NAME perf.interpreter_benchmark COMMAND interpreter_benchmark --benchmark_min_time=0.01)
set_tests_properties(perf.interpreter_benchmark PROPERTIES LABELS "nightly;perf")

add_executable(cost_model_benchmark cost_model_benchmark.cpp)
mpshade_target_defaults(cost_model_benchmark)
target_link_libraries(cost_model_benchmark PRIVATE mpshade_perf_support mpshade_render mpshade_gl benchmark::benchmark)
add_test(NAME perf.cost_model_benchmark COMMAND cost_model_benchmark --benchmark_min_time=0.01)
set_tests_properties(perf.cost_model_benchmark PROPERTIES LABELS "nightly;perf")

add_executable(fill_rate_benchmark fill_rate_benchmark.cpp)
mpshade_target_defaults(fill_rate_benchmark)
target_link_libraries(fill_rate_benchmark PRIVATE mpshade_perf_support mpshade_gl benchmark::benchmark)
add_test(NAME perf.fill_rate_benchmark COMMAND fill_rate_benchmark --benchmark_min_time=0.01 --benchmark_filter=/256/)
set_tests_properties(perf.fill_rate_benchmark PROPERTIES LABELS "nightly;perf")

add_executable(shader_frame_benchmark shader_frame_benchmark.cpp)
mpshade_target_defaults(shader_frame_benchmark)
target_link_libraries(shader_frame_benchmark PRIVATE mpshade_perf_support mpshade_gl benchmark::benchmark)
add_test(NAME perf.shader_frame_benchmark COMMAND shader_frame_benchmark --benchmark_min_time=0.01
                                                  --benchmark_filter=^table1/.*/fp16/|diffuse_sphere)
set_tests_properties(perf.shader_frame_benchmark PROPERTIES LABELS "nightly;perf")

add_executable(compile_benchmark compile_benchmark.cpp)
mpshade_target_defaults(compile_benchmark)
target_link_libraries(compile_benchmark PRIVATE mpshade_perf_support mpshade_conformance_runner mpshade_support
                      benchmark::benchmark)
add_test(NAME perf.compile_benchmark COMMAND compile_benchmark --corpus ${PROJECT_SOURCE_DIR}/corpus/published)
set_tests_properties(perf.compile_benchmark PROPERTIES LABELS "nightly;perf")

# `benchmarks`: every *_benchmark executable of this folder, so that ci/nightly builds what it runs and no tests.
get_property(perf_targets DIRECTORY PROPERTY BUILDSYSTEM_TARGETS)
list(FILTER perf_targets INCLUDE REGEX "_benchmark$")
add_custom_target(benchmarks DEPENDS ${perf_targets})
