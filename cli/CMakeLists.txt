# cli/: the mpshade command. The only place that sees every stage (core, refrender, conformance, reports, perf).
add_executable(mpshade
  main.cpp
  command_check.cpp
  command_compile.cpp
  compiler_options.cpp
  command_render.cpp
  command_ref.cpp
  command_diff.cpp
  command_conform.cpp
  command_compare_runs.cpp
  corpus_options.cpp
  command_sweep.cpp
  command_perf.cpp
  command_perf_passcount.cpp
  command_perf_partition.cpp
  command_perf_record.cpp
  command_perf_check.cpp
  command_perf_dashboard.cpp
  command_info.cpp
  command_triage.cpp
  scene_options.cpp)
mpshade_target_defaults(mpshade)
target_link_libraries(mpshade PRIVATE mpshade_support mpshade_scene mpshade_gl mpshade_lang mpshade_ir mpshade_select
                                      mpshade_image mpshade_textures mpshade_testfile mpshade_render mpshade_reference mpshade_metrics mpshade_conformance_runner mpshade_reports mpshade_perf CLI11::CLI11
                                      nlohmann_json::nlohmann_json)
# `mpshade perf record` names the build configuration of the mpshade that records when nothing else says it.
target_compile_definitions(mpshade PRIVATE MPSHADE_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
