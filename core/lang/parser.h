// Stage "parse": recursive descent from preprocessed tokens to the syntax tree (ast.h). Accepts the
// union of both dialects' syntax; what belongs to which dialect is the checker's business, so that
// "this is an isl+ extension" can be said with the types in hand.
#pragma once

#include <memory>
#include <vector>

#include "core/lang/ast.h"
#include "core/lang/diagnostics.h"
#include "core/lang/token.h"

namespace mpshade::lang {

struct ParseOptions {
  // Deepest nesting of statements and expressions. Deeper input is refused with "nesting too deep"
  // instead of overflowing the stack (of the parser, the checker or any later tree walk).
  int max_nesting = 1000;
};

// Always returns a tree (possibly partial); every syntax error is reported to `diagnostics`, and
// parsing resumes at the next statement or declaration so independent errors are all reported.
std::unique_ptr<ast::Program> parse(const std::vector<Token>& tokens, const ParseOptions& options,
                                    Diagnostics& diagnostics);

}  // namespace mpshade::lang
