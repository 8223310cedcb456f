# libFuzzer targets (clang only, -DMPSHADE_FUZZ=ON; not part of the default build or ctest).
# Run:  CC=clang CXX=clang++ cmake -S . -B build-fuzz -DMPSHADE_FUZZ=ON
#       cmake --build build-fuzz --target isl_frontend_fuzzer
#       build-fuzz/bin/isl_frontend_fuzzer -max_total_time=300 corpus-dir conformance/fuzz/seeds
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MPSHADE_FUZZ needs clang (configure with CC=clang CXX=clang++)")
endif()
set(MPSHADE_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
# The code under test is instrumented too, so that coverage guides the fuzzer through it.
foreach(library mpshade_lang mpshade_support mpshade_build_info)
  target_compile_options(${library} PRIVATE ${MPSHADE_FUZZ_FLAGS})
endforeach()
add_executable(isl_frontend_fuzzer isl_frontend_fuzzer.cpp)
mpshade_target_defaults(isl_frontend_fuzzer)
target_compile_options(isl_frontend_fuzzer PRIVATE ${MPSHADE_FUZZ_FLAGS})
target_link_options(isl_frontend_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(isl_frontend_fuzzer PRIVATE mpshade_lang)
