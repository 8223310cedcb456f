// The front end as one call: read -> preprocess (which lexes) -> parse -> check -> fold. This is how
// the compiler, the reference interpreter and `mpshade check` use core/lang.
//
//   lang::FrontEndOptions options;                 // dialect, -I folders, uniform inputs
//   lang::FrontEndResult result = lang::parse_and_check("shader.isl", options);
//   std::cerr << result.diagnostics->render_all();
//   if (result.ok()) walk(*result.program->ast);   // typed AST: every Expr has its Type
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/lang/checker.h"
#include "core/lang/diagnostics.h"
#include "core/lang/dialect.h"
#include "core/lang/fold.h"
#include "core/lang/parser.h"
#include "core/lang/preprocessor.h"
#include "core/lang/source_manager.h"

namespace mpshade::lang {

struct FrontEndOptions {
  std::optional<Dialect> dialect;  // unset: dialect_for_path (isl+ for *.islp)
  PreprocessOptions preprocess;
  ParseOptions parse;
  UniformInputs uniforms;
  bool fold = true;
  std::size_t error_limit = 50;
};

struct FrontEndResult {
  std::unique_ptr<SourceManager> sources;    // owns the text every location points into
  std::unique_ptr<Diagnostics> diagnostics;  // all stages' diagnostics, in report order
  std::optional<TypedProgram> program;       // present once parsing produced a tree (even with errors)
  std::optional<FoldResult> folded;          // present when the program checked without errors
  Dialect dialect = Dialect::isl;

  bool ok() const { return program && !diagnostics->has_errors(); }
};

// Runs the front end on a file. A file that cannot be read is an error diagnostic, not an exception.
FrontEndResult parse_and_check(const std::string& path, const FrontEndOptions& options);

// The same on source text held in memory (tests, fuzzing, the embedded API); `name` appears in
// diagnostics and is the folder for quoted #includes.
FrontEndResult parse_and_check_source(const std::string& name, std::string text, const FrontEndOptions& options);

}  // namespace mpshade::lang
