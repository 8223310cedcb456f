mpshade_add_library(mpshade_scene
  SOURCES vector_math.cpp camera.cpp geometry.cpp texture.cpp scene.cpp screen_bounds.cpp scene_settings.cpp
  DEPENDS mpshade_support)
