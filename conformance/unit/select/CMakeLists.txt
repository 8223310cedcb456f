mpshade_add_gtest(select_tests SOURCES tree_matcher_test.cpp DEPENDS mpshade_select LABELS "unit;select")
