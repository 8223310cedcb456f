// Test helper shared by the select tests: an ISL source string through the front end, the lowering and
// gl12 selection, keeping every stage's result and the first error as text.
#pragma once

#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "core/ir/lower_ast.h"
#include "core/lang/frontend.h"
#include "core/select/gl12.h"

namespace mpshade::testing {

struct Compiled {
  lang::FrontEndResult front_end;  // owns the AST the hidden parameters' closures read
  std::optional<ir::LoweredShader> lowered;
  std::optional<select::SelectionResult> selection;
  std::string errors;  // the front end's and the lowering's diagnostics, or "file:line: message" of selection
};

inline Compiled compile_source(const std::string& source, const select::SelectionOptions& options,
                               const ir::LoweringInputs& inputs = {}, const std::string& name = "test.isl") {
  Compiled result{lang::parse_and_check_source(name, source, {}), {}, {}, {}};
  if (!result.front_end.ok()) {
    result.errors = result.front_end.diagnostics->render_all();
    return result;
  }
  result.lowered =
      ir::lower_shader(*result.front_end.program, *result.front_end.sources, inputs, *result.front_end.diagnostics);
  if (!result.lowered) {
    result.errors = result.front_end.diagnostics->render_all();
    return result;
  }
  try {
    result.selection = select::select_gl12(result.lowered->shader, options);
  } catch (const select::SelectionError& error) {
    result.errors = error.origin().file + ":" + std::to_string(error.origin().line) + ": " + error.what();
  }
  return result;
}

// The compiled program; a test failure (with the errors) when compilation failed.
inline const pass::PassProgram& program_of(const Compiled& c) {
  EXPECT_TRUE(c.selection.has_value()) << c.errors;
  static const pass::PassProgram empty;
  return c.selection ? c.selection->program : empty;
}

}  // namespace mpshade::testing
