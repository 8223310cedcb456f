# core/render: the product's pipeline driver. A scene request in, an image out: shader reading, the one
# compile pipeline (front end → lowering → gl12 selection) and execution on the GL executor.
mpshade_add_library(mpshade_shader_reading SOURCES shader_reading.cpp DEPENDS mpshade_lang mpshade_scene)
mpshade_add_library(mpshade_render
  SOURCES shader_compilation.cpp multipass_render.cpp
  DEPENDS mpshade_shader_reading mpshade_ir mpshade_select mpshade_gl mpshade_image mpshade_scene mpshade_support)
