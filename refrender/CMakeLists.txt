# refrender/: the reference side (fp64 interpreter, pass simulator, POV-Ray bridge). May depend on core/.
mpshade_add_library(mpshade_reference
  SOURCES texture_sampling.cpp format_emulation.cpp
  DEPENDS mpshade_scene mpshade_support)
