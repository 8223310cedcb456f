# conformance/povray: the reference against POV-Ray 3.7 (issue 8, refrender/POVRAY.md). Label
# refrender.povray; part of ./ci/test. Needs the povray executable (ci/setup installs it).
mpshade_add_library(mpshade_povray_crosscheck
  SOURCES povray_crosscheck.cpp
  DEPENDS mpshade_povray mpshade_reference mpshade_metrics mpshade_lang mpshade_textures mpshade_image)
mpshade_add_gtest(povray_crosscheck_tests
  SOURCES povray_crosscheck_test.cpp pov_runner_test.cpp pov_export_test.cpp
  DEPENDS mpshade_povray_crosscheck mpshade_povray
  LABELS "refrender.povray;refrender")
