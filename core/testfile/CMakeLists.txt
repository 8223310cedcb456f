# core/testfile: the shader test file format (corpus/README.md), its one reader and its one writer.
mpshade_add_library(mpshade_testfile SOURCES test_file.cpp DEPENDS mpshade_scene mpshade_select mpshade_support)
