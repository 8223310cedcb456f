// The tokens of ISL: every kind is listed once in MPSHADE_TOKEN_KINDS, from which the enum and the
// spelling table are generated.
#pragma once

#include <string>
#include <string_view>

#include "core/lang/source_manager.h"

namespace mpshade::lang {

// X(name, spelling): spelling is what diagnostics print for the token kind.
#define MPSHADE_TOKEN_KINDS(X)         \
  X(end_of_file, "end of file")        \
  X(identifier, "identifier")          \
  X(number, "number")                  \
  X(string_literal, "string")          \
  X(hash, "'#'")                       \
  X(kw_uniform, "'uniform'")           \
  X(kw_parameter, "'parameter'")       \
  X(kw_varying, "'varying'")           \
  X(kw_float, "'float'")               \
  X(kw_color, "'color'")               \
  X(kw_matrix, "'matrix'")             \
  X(kw_string, "'string'")             \
  X(kw_surface, "'surface'")           \
  X(kw_atmosphere, "'atmosphere'")     \
  X(kw_ambientlight, "'ambientlight'") \
  X(kw_distantlight, "'distantlight'") \
  X(kw_pointlight, "'pointlight'")     \
  X(kw_if, "'if'")                     \
  X(kw_else, "'else'")                 \
  X(kw_repeat, "'repeat'")             \
  X(kw_while, "'while'")               \
  X(kw_return, "'return'")             \
  X(kw_table, "'table'")               \
  X(l_paren, "'('")                    \
  X(r_paren, "')'")                    \
  X(l_brace, "'{'")                    \
  X(r_brace, "'}'")                    \
  X(l_bracket, "'['")                  \
  X(r_bracket, "']'")                  \
  X(comma, "','")                      \
  X(semicolon, "';'")                  \
  X(dot, "'.'")                        \
  X(plus, "'+'")                       \
  X(minus, "'-'")                      \
  X(star, "'*'")                       \
  X(slash, "'/'")                      \
  X(assign, "'='")                     \
  X(plus_assign, "'+='")               \
  X(minus_assign, "'-='")              \
  X(star_assign, "'*='")               \
  X(slash_assign, "'/='")              \
  X(equal, "'=='")                     \
  X(not_equal, "'!='")                 \
  X(less, "'<'")                       \
  X(less_equal, "'<='")                \
  X(greater, "'>'")                    \
  X(greater_equal, "'>='")             \
  X(and_and, "'&&'")                   \
  X(or_or, "'||'")                     \
  X(bang, "'!'")

enum class TokenKind : unsigned char {
#define MPSHADE_TOKEN_ENUM(name, spelling) name,
  MPSHADE_TOKEN_KINDS(MPSHADE_TOKEN_ENUM)
#undef MPSHADE_TOKEN_ENUM
};

const char* token_kind_spelling(TokenKind kind);

struct Token {
  TokenKind kind = TokenKind::end_of_file;
  SourceRange range;
  std::string_view text;       // the bytes of the token in its file (for macros: in the #define)
  bool at_line_start = false;  // first token on its line: a '#' here starts a directive
  double number = 0;           // the value of a number token
  std::string string_value;    // the decoded value of a string token (escapes applied)
};

}  // namespace mpshade::lang
