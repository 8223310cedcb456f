mpshade_add_gtest(pass_tests SOURCES pass_text_test.cpp DEPENDS mpshade_pass LABELS "unit;pass")
