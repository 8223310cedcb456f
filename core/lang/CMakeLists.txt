# core/lang: the ISL front end (source manager, preprocessor, lexer, parser, checker, folding) and the
# embedded C++ API that builds the same syntax tree.
mpshade_add_library(mpshade_lang
  SOURCES
    source_manager.cpp diagnostics.cpp lexer.cpp preprocessor.cpp ast.cpp ast_printer.cpp source_printer.cpp
    types.cpp value.cpp builtins.cpp parser.cpp checker.cpp fold.cpp frontend.cpp
    embedded/shader_builder.cpp
  DEPENDS mpshade_support)
