# refrender/: the reference side (fp64 interpreter, pass simulator, POV-Ray bridge). May depend on core/.
mpshade_add_library(mpshade_reference
  SOURCES texture_sampling.cpp format_emulation.cpp lighting.cpp sphere_map.cpp surface_samples.cpp pass_simulator.cpp ray_caster.cpp
          interpreter.cpp reference_render.cpp
  DEPENDS mpshade_scene mpshade_pass mpshade_gl mpshade_lang mpshade_shader_reading mpshade_image mpshade_support)
add_subdirectory(povray)  # the POV-Ray bridge (issue 8): scene exporter and headless runner
