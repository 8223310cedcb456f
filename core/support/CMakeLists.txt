add_library(mpshade_build_info STATIC ${MPSHADE_BUILD_INFO_CPP})
add_dependencies(mpshade_build_info mpshade_build_info_generate)
mpshade_target_defaults(mpshade_build_info)

mpshade_add_library(mpshade_support
  SOURCES internal_error.cpp input_file.cpp output_file.cpp precision.cpp quantiles.cpp resource_limits.cpp
  DEPENDS mpshade_build_info)
