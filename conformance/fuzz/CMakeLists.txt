# libFuzzer targets (clang only, -DMPSHADE_FUZZ=ON; not part of the default build or ctest). `ci/fuzz` builds
# them in build-fuzz/ and runs each for a while with seeds from the shader corpus (ci/nightly calls it).
# By hand:  CC=clang CXX=clang++ cmake -S . -B build-fuzz -DMPSHADE_FUZZ=ON
#           cmake --build build-fuzz --target isl_frontend_fuzzer testfile_fuzzer pass_list_fuzzer
#           build-fuzz/bin/isl_frontend_fuzzer -max_total_time=300 corpus-dir conformance/fuzz/seeds
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MPSHADE_FUZZ needs clang (configure with CC=clang CXX=clang++)")
endif()
set(MPSHADE_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
# The code under test is instrumented too, so that coverage guides the fuzzer through it.
foreach(library mpshade_lang mpshade_support mpshade_build_info mpshade_testfile mpshade_scene mpshade_pass)
  target_compile_options(${library} PRIVATE ${MPSHADE_FUZZ_FLAGS})
endforeach()
add_executable(isl_frontend_fuzzer isl_frontend_fuzzer.cpp)
mpshade_target_defaults(isl_frontend_fuzzer)
target_compile_options(isl_frontend_fuzzer PRIVATE ${MPSHADE_FUZZ_FLAGS})
target_link_options(isl_frontend_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(isl_frontend_fuzzer PRIVATE mpshade_lang)

add_executable(testfile_fuzzer testfile_fuzzer.cpp)
mpshade_target_defaults(testfile_fuzzer)
target_compile_options(testfile_fuzzer PRIVATE ${MPSHADE_FUZZ_FLAGS})
target_link_options(testfile_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(testfile_fuzzer PRIVATE mpshade_testfile)

add_executable(pass_list_fuzzer pass_list_fuzzer.cpp)
mpshade_target_defaults(pass_list_fuzzer)
target_compile_options(pass_list_fuzzer PRIVATE ${MPSHADE_FUZZ_FLAGS})
target_link_options(pass_list_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(pass_list_fuzzer PRIVATE mpshade_pass)
