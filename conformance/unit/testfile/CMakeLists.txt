mpshade_add_gtest(testfile_tests
  SOURCES test_file_test.cpp
  DEPENDS mpshade_testfile mpshade_scene
  LABELS "unit;testfile")
