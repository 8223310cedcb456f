mpshade_add_gtest(scene_tests
  SOURCES vector_math_test.cpp geometry_test.cpp texture_test.cpp gbuffer_test.cpp scene_settings_test.cpp
  DEPENDS mpshade_scene mpshade_gl mpshade_test_support
  LABELS "unit;scene")
