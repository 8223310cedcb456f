mpshade_add_gtest(image_tests
  SOURCES image_test.cpp texture_files_test.cpp
  DEPENDS mpshade_image mpshade_textures OpenImageIO::OpenImageIO PNG::PNG
  LABELS "unit;image")
