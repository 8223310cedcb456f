mpshade_add_gtest(image_tests
  SOURCES image_test.cpp
  DEPENDS mpshade_image OpenImageIO::OpenImageIO
  LABELS "unit;image")
