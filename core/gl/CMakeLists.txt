mpshade_add_library(mpshade_gl
  SOURCES gl_error.cpp offscreen_context.cpp render_target.cpp format_probe.cpp
  DEPENDS mpshade_support PkgConfig::OSMESA)
