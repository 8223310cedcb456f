// Stage "preprocess": #include, #define (object-like), #undef, #ifdef/#ifndef/#else/#endif and
// #pragma once, applied to the token streams of the lexer. Included files are lexed here, on demand.
#pragma once

#include <string>
#include <vector>

#include "core/lang/diagnostics.h"
#include "core/lang/source_manager.h"
#include "core/lang/token.h"

namespace mpshade::lang {

struct PreprocessOptions {
  std::vector<std::string> include_directories;  // -I, searched after the including file's folder
  int max_include_depth = 64;
};

// The tokens of `main_file` with every directive applied and every macro expanded, ending with one
// end_of_file token. A token that comes from a macro carries the location of the macro's use, so
// diagnostics point into the shader that used it.
std::vector<Token> preprocess(SourceManager& sources, FileId main_file, const PreprocessOptions& options,
                              Diagnostics& diagnostics);

}  // namespace mpshade::lang
