# mpshade: multipass shading compiler and executor, with its differential testing and performance harness.
cmake_minimum_required(VERSION 3.25)
project(mpshade VERSION 0.1.0 DESCRIPTION "Multipass shading compiler and executor for ISL" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Every executable lands in build/bin (or build-asan/bin), so scripts and tests find them in one place.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(MPSHADE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MPSHADE_FUZZ "Build the libFuzzer targets in conformance/fuzz (needs clang)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(MpshadeDependencies)
include(MpshadeTargets)
include(MpshadeBuildInfo)

enable_testing()
include(GoogleTest)

add_subdirectory(core)
add_subdirectory(refrender)
add_subdirectory(conformance)
add_subdirectory(perf)
add_subdirectory(reports)
add_subdirectory(corpus)
add_subdirectory(cli)
add_subdirectory(ci)
