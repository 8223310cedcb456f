# perf/: Google Benchmark suites (see README.md). Benchmarks land in build/bin and are not run by ./ci/test;
# each has a short "nightly"-labelled ctest so that the nightly run keeps them working.
add_executable(flip_benchmark flip_benchmark.cpp)
mpshade_target_defaults(flip_benchmark)
target_link_libraries(flip_benchmark PRIVATE mpshade_metrics benchmark::benchmark)
add_test(NAME perf.flip_benchmark COMMAND flip_benchmark --benchmark_min_time=0.01)
set_tests_properties(perf.flip_benchmark PROPERTIES LABELS "nightly;perf")

add_executable(pass_kind_benchmark pass_kind_benchmark.cpp)
mpshade_target_defaults(pass_kind_benchmark)
target_link_libraries(pass_kind_benchmark PRIVATE mpshade_gl benchmark::benchmark)
add_test(NAME perf.pass_kind_benchmark COMMAND pass_kind_benchmark --benchmark_min_time=0.01)
set_tests_properties(perf.pass_kind_benchmark PROPERTIES LABELS "nightly;perf")

add_executable(interpreter_benchmark interpreter_benchmark.cpp)
mpshade_target_defaults(interpreter_benchmark)
target_link_libraries(interpreter_benchmark PRIVATE mpshade_reference mpshade_lang mpshade_textures benchmark::benchmark)
add_test(NAME perf.interpreter_benchmark COMMAND interpreter_benchmark --benchmark_min_time=0.01)
set_tests_properties(perf.interpreter_benchmark PROPERTIES LABELS "nightly;perf")

add_executable(cost_model_benchmark cost_model_benchmark.cpp)
mpshade_target_defaults(cost_model_benchmark)
target_link_libraries(cost_model_benchmark PRIVATE mpshade_render mpshade_gl benchmark::benchmark)
add_test(NAME perf.cost_model_benchmark COMMAND cost_model_benchmark --benchmark_min_time=0.01)
set_tests_properties(perf.cost_model_benchmark PROPERTIES LABELS "nightly;perf")
