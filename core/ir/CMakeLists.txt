mpshade_add_library(mpshade_ir SOURCES ir_printer.cpp shader_builder.cpp lower_ast.cpp lower_values.cpp lower_math.cpp lower_lighting.cpp
                    lower_statements.cpp value_ranges.cpp
                    DEPENDS mpshade_lang mpshade_pass mpshade_scene mpshade_support)
