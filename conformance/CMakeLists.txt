# conformance/: GoogleTest suites (unit tests of every stage, command-line tests, later the corpus run).
add_subdirectory(support)
add_subdirectory(unit)
if(MPSHADE_FUZZ)
  add_subdirectory(fuzz)
endif()
