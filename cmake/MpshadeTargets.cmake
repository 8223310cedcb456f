# Project-wide target conventions: warnings as errors for our code, sanitizers, and helpers that
# declare libraries, executables and GoogleTest suites the same way everywhere.

set(MPSHADE_WARNING_FLAGS -Wall -Wextra -Wpedantic -Werror)
# GCC 12 at -O3 (the release preset) reports a false -Wrestrict inside std::string's inlined copy (GCC bug
# 105329), which -Werror turns into a failed build of core/support/internal_error.cpp.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  list(APPEND MPSHADE_WARNING_FLAGS $<$<CONFIG:Release>:-Wno-restrict>)
endif()

if(MPSHADE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# mpshade_target_defaults(TARGET): our warning flags and the repository root on the include path,
# so that project headers are included as "core/gl/framebuffer.h".
function(mpshade_target_defaults target)
  target_compile_options(${target} PRIVATE ${MPSHADE_WARNING_FLAGS})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
endfunction()

# mpshade_add_library(NAME SOURCES ... [DEPENDS ...]): a static library of the project.
function(mpshade_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  mpshade_target_defaults(${name})
  target_link_libraries(${name} PUBLIC ${ARG_DEPENDS} PRIVATE ${ARG_PRIVATE_DEPENDS})
endfunction()

# mpshade_add_gtest(NAME SOURCES ... DEPENDS ... [LABELS ...]): a GoogleTest executable that ctest runs as one
# test, the whole suite in one process (`ctest -R NAME`), writing every case to
# build/unit-results/NAME.xml (JUnit). One case: `build/bin/NAME --gtest_filter='Suite.Case'`. Every suite
# carries the "unit" label unless LABELS says otherwise. Running a suite in one process is also a check: a
# case that leaves state behind (GL objects, environment variables) breaks a later case of the same run
# (docs/ARCHITECTURE.md, "Tests in one process").
function(mpshade_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS;LABELS" ${ARGN})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  mpshade_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS} GTest::gtest GTest::gmock GTest::gtest_main)
  add_test(NAME ${name} COMMAND ${name} --gtest_output=xml:${CMAKE_BINARY_DIR}/unit-results/${name}.xml
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}")
endfunction()
