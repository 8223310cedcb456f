mpshade_add_library(mpshade_ir SOURCES ir_printer.cpp shader_builder.cpp lower_ast.cpp value_ranges.cpp
                    DEPENDS mpshade_lang mpshade_pass mpshade_scene mpshade_support)
