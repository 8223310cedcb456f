// The tree dump of `mpshade check --dump-ast`: one node per line, indented, with its kind, its
// source position, its attributes and, once checked, its type with the data class.
#pragma once

#include <string>

#include "core/lang/ast.h"

namespace mpshade::lang {

// E.g.  "Assign 3:3 op='*='" then, indented, "VariableRef 3:3 'FB' : varying color".
std::string dump_ast(const ast::Node& root);

}  // namespace mpshade::lang
