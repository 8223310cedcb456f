mpshade_add_gtest(pass_tests SOURCES pass_text_test.cpp pass_list_reader_test.cpp DEPENDS mpshade_pass LABELS "unit;pass")
mpshade_add_gtest(pass_list_corpus_tests SOURCES pass_list_corpus_test.cpp
  DEPENDS mpshade_conformance_runner mpshade_render mpshade_testfile LABELS "unit;pass")
