// Prints a syntax tree back as ISL source: the embedded C++ API's output, and the round trip that
// tests the parser against it. Checker-inserted Convert nodes are invisible (they are implicit in ISL).
#pragma once

#include <string>

#include "core/lang/ast.h"

namespace mpshade::lang {

std::string print_isl(const ast::Program& program);
std::string print_isl_expression(const ast::Expr& expr);

}  // namespace mpshade::lang
