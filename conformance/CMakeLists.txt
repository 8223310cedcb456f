# conformance/: GoogleTest suites (unit tests of every stage, command-line tests, later the corpus run)
# and the metrics library every verdict uses.
add_subdirectory(support)
add_subdirectory(metrics)
add_subdirectory(unit)
if(MPSHADE_FUZZ)
  add_subdirectory(fuzz)
endif()
