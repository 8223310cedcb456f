// The front-end driver: each stage in order, in one flat list.
#include "core/lang/frontend.h"

namespace mpshade::lang {

namespace {

FrontEndResult run_stages(FrontEndResult result, FileId main_file, const std::string& name,
                          const FrontEndOptions& options) {
  result.dialect = options.dialect.value_or(dialect_for_path(name));
  Diagnostics& diagnostics = *result.diagnostics;

  std::vector<Token> tokens = preprocess(*result.sources, main_file, options.preprocess, diagnostics);
  std::unique_ptr<ast::Program> tree = parse(tokens, options.parse, diagnostics);
  result.program = check(std::move(tree), result.dialect, diagnostics);
  if (options.fold && !diagnostics.has_errors()) {
    result.folded = fold_uniforms(*result.program, options.uniforms, diagnostics);
  }
  return result;
}

FrontEndResult empty_result(std::size_t error_limit) {
  FrontEndResult result;
  result.sources = std::make_unique<SourceManager>();
  result.diagnostics = std::make_unique<Diagnostics>(*result.sources, error_limit);
  return result;
}

}  // namespace

FrontEndResult parse_and_check(const std::string& path, const FrontEndOptions& options) {
  FrontEndResult result = empty_result(options.error_limit);
  std::string reason;
  std::optional<FileId> file = result.sources->load_file(path, {}, reason);
  if (!file) {
    result.diagnostics->error({}, "cannot read '" + path + "': " + reason);
    return result;
  }
  return run_stages(std::move(result), *file, path, options);
}

FrontEndResult parse_and_check_source(const std::string& name, std::string text, const FrontEndOptions& options) {
  FrontEndResult result = empty_result(options.error_limit);
  FileId file = result.sources->add_buffer(name, std::move(text));
  return run_stages(std::move(result), file, name, options);
}

}  // namespace mpshade::lang
