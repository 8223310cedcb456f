mpshade_add_gtest(select_tests
  SOURCES tree_matcher_test.cpp gl12_test.cpp cost_model_test.cpp lower_ast_test.cpp golden_test.cpp math_tables_test.cpp
          math_tables_gl_test.cpp light_shader_test.cpp glsl_test.cpp combiners_test.cpp
          glsl_partition_test.cpp
  DEPENDS mpshade_select mpshade_ir mpshade_lang mpshade_reference mpshade_render mpshade_testfile mpshade_gl
          mpshade_test_support
  LABELS "unit;select")
