mpshade_add_library(mpshade_gl
  SOURCES gl_error.cpp offscreen_context.cpp render_target.cpp format_probe.cpp internal_program.cpp
          mesh_buffer.cpp gbuffer.cpp texture_object.cpp pass_executor.cpp gl_entry_points.cpp
          fragment_program_glsl.cpp
          state_mutation.cpp
  DEPENDS mpshade_support mpshade_scene mpshade_pass PkgConfig::OSMESA)
