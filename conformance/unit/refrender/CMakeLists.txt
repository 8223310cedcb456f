mpshade_add_gtest(refrender_tests
  SOURCES texture_sampling_test.cpp format_emulation_test.cpp pass_oracles_test.cpp ray_caster_test.cpp interpreter_test.cpp
  DEPENDS mpshade_reference mpshade_gl mpshade_lang mpshade_textures mpshade_image mpshade_test_support
  LABELS "unit;refrender")
