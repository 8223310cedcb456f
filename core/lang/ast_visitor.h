// Dispatch over the node kinds of ast_nodes.def. A visitor derives from ConstVisitor<Derived, Result>
// and defines visit(const Kind&) for every kind; a missing one is a compile error, so adding a node
// kind to ast_nodes.def finds every visitor that must learn about it.
#pragma once

#include "core/lang/ast.h"
#include "core/support/internal_error.h"

namespace mpshade::lang::ast {

template <typename Derived, typename Result = void>
class ConstVisitor {
 public:
  Result dispatch(const Node& node) {
    Derived& self = static_cast<Derived&>(*this);
    switch (node.kind) {
#define MPSHADE_AST_VISIT_CASE(Name) \
  case NodeKind::Name:               \
    return self.visit(static_cast<const Name&>(node));
#define MPSHADE_AST_EXPR(Name) MPSHADE_AST_VISIT_CASE(Name)
#define MPSHADE_AST_STMT(Name) MPSHADE_AST_VISIT_CASE(Name)
#define MPSHADE_AST_DECL(Name) MPSHADE_AST_VISIT_CASE(Name)
#define MPSHADE_AST_TOP(Name) MPSHADE_AST_VISIT_CASE(Name)
#include "core/lang/ast_nodes.def"
#undef MPSHADE_AST_VISIT_CASE
    }
    MPSHADE_UNREACHABLE("node kind out of range");
  }
};

}  // namespace mpshade::lang::ast
