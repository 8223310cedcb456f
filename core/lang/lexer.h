// Stage "lex": turns the bytes of one source file into tokens. Never fails: bad bytes, unterminated
// comments and strings, bad numbers become diagnostics, and lexing goes on after them.
#pragma once

#include <vector>

#include "core/lang/diagnostics.h"
#include "core/lang/source_manager.h"
#include "core/lang/token.h"

namespace mpshade::lang {

// The tokens of `file`, ending with one end_of_file token. Preprocessor directives are not
// interpreted here: '#' is a token, and Token::at_line_start tells the preprocessor where lines begin.
std::vector<Token> lex(const SourceManager& sources, FileId file, Diagnostics& diagnostics);

// Whether `text` is the spelling of an ISL keyword (the embedded printer avoids them as names).
bool is_keyword(std::string_view text);

}  // namespace mpshade::lang
