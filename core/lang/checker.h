// Stage "check": the ISL type checker. Resolves every name (static scoping, spec IX), types every
// expression with its data class and base type (spec III-VIII), makes implicit conversions explicit
// (Convert nodes), resolves built-in calls against the one table (builtins.h), enforces the assignment
// forms into FB and varying variables, the statement and return rules, and the dialect boundary
// between isl and isl+. Warns on legal but dubious code.
#pragma once

#include <deque>
#include <memory>

#include "core/lang/ast.h"
#include "core/lang/diagnostics.h"
#include "core/lang/dialect.h"

namespace mpshade::lang {

// The checked program: the same tree, annotated, plus the symbols its nodes point at.
struct TypedProgram {
  std::unique_ptr<ast::Program> ast;
  std::deque<ast::Symbol> symbols;           // owns every Symbol the tree points at (stable addresses)
  const ast::FunctionDef* shader = nullptr;  // the file's one shader, if it defines one
  Dialect dialect = Dialect::isl;
};

// The names every shader sees without declaring them (spec IV and the paper's uniform globals).
struct PredefinedVariable {
  const char* name;
  Type type;
  const char* meaning;
};
const std::vector<PredefinedVariable>& predefined_variables();

// Checks `program` in `dialect`. Every independent error is reported; the tree is annotated even where
// it is wrong (with error types), so that later walks never meet an unchecked node.
TypedProgram check(std::unique_ptr<ast::Program> program, Dialect dialect, Diagnostics& diagnostics);

}  // namespace mpshade::lang
