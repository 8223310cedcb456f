# refrender/povray: the POV-Ray bridge — the scene exporter and the headless runner (refrender/POVRAY.md).
mpshade_add_library(mpshade_povray
  SOURCES pov_export.cpp pov_runner.cpp temporary_folder.cpp
  DEPENDS mpshade_scene mpshade_image mpshade_support)
