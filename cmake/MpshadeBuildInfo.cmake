# Generates build_info.cpp (version and git commit) at every build, rewriting it only when the commit
# changes, so `mpshade --version` names the commit it was built from without forcing rebuilds.

set(MPSHADE_BUILD_INFO_CPP ${CMAKE_BINARY_DIR}/generated/build_info.cpp)
add_custom_target(mpshade_build_info_generate
  BYPRODUCTS ${MPSHADE_BUILD_INFO_CPP}
  COMMAND ${CMAKE_COMMAND}
          -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUTPUT=${MPSHADE_BUILD_INFO_CPP}
          -DVERSION=${PROJECT_VERSION}
          -P ${PROJECT_SOURCE_DIR}/cmake/WriteBuildInfo.cmake
  COMMENT "Recording the git commit for --version"
  VERBATIM)
