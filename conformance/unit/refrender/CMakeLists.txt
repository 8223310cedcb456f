mpshade_add_gtest(refrender_tests
  SOURCES texture_sampling_test.cpp format_emulation_test.cpp pass_oracles_test.cpp ray_caster_test.cpp
  DEPENDS mpshade_reference mpshade_gl mpshade_test_support
  LABELS "unit;refrender")

# The reference interpreter (issue 4): its own binary, because it reads texture files through OpenImageIO
# (core/textures), which the GL-only oracle tests above do not need to load.
mpshade_add_gtest(interpreter_tests
  SOURCES interpreter_test.cpp
  DEPENDS mpshade_reference mpshade_gl mpshade_lang mpshade_textures mpshade_image mpshade_test_support
  LABELS "unit;refrender")
