// mpshade check: parse and type-check ISL shaders, print their diagnostics (and, on request, the typed
// AST), and exit 0 when every file is valid, 1 when any has an error.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "cli/command.h"
#include "cli/exit_codes.h"
#include "core/lang/ast_printer.h"
#include "core/lang/builtins.h"
#include "core/lang/frontend.h"

namespace mpshade::cli {

namespace {

struct CheckOptions {
  std::string dialect;  // empty: by file name (isl+ for *.islp)
  std::vector<std::string> include_directories;
  std::vector<std::string> files;
  bool dump_ast = false;
  bool dump_folded = false;
  bool list_builtins = false;
};

void print_builtins() {
  for (const lang::BuiltinSignature& signature : lang::builtin_signatures()) {
    std::printf("%-5s %s\n      %s\n", lang::dialect_name(signature.dialect), signature.signature_text().c_str(),
                signature.meaning);
  }
}

void print_folded(const lang::FrontEndResult& result) {
  if (!result.folded) return;
  // In source order: collect and sort by position so the listing is stable.
  std::vector<std::pair<const lang::ast::Expr*, const lang::Value*>> entries;
  for (const auto& [expr, value] : result.folded->values) {
    if (expr->kind == lang::ast::NodeKind::FloatLiteral || expr->kind == lang::ast::NodeKind::StringLiteral) continue;
    entries.emplace_back(expr, &value);
  }
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    const auto& x = a.first->range.begin;
    const auto& y = b.first->range.begin;
    return std::tie(x.file, x.offset, a.first->range.end.offset) <
           std::tie(y.file, y.offset, b.first->range.end.offset);
  });
  for (const auto& [expr, value] : entries) {
    std::printf("folded %u:%u %s = %s\n", expr->range.begin.line, expr->range.begin.column,
                lang::ast::node_kind_name(expr->kind), value->to_string().c_str());
  }
}

int run_check(const CheckOptions& options) {
  if (options.list_builtins) {
    print_builtins();
    if (options.files.empty()) return exit_success;
  }
  if (options.files.empty()) {
    std::fprintf(stderr, "mpshade check: error: no shader file given\nhint: run 'mpshade check --help'\n");
    return exit_usage;
  }
  lang::FrontEndOptions front_end;
  if (!options.dialect.empty()) front_end.dialect = lang::parse_dialect(options.dialect);
  front_end.preprocess.include_directories = options.include_directories;
  bool any_error = false;
  for (const std::string& file : options.files) {
    lang::FrontEndResult result = lang::parse_and_check(file, front_end);
    std::string diagnostics = result.diagnostics->render_all();
    if (!diagnostics.empty()) {
      // Whole-file problems (unreadable) carry no location: name the file as the CLI convention says.
      if (!result.program) {
        std::fprintf(stderr, "mpshade check: %s", diagnostics.c_str());
      } else {
        std::fputs(diagnostics.c_str(), stderr);
      }
    }
    if (result.diagnostics->has_errors()) any_error = true;
    if (options.dump_ast && result.program) {
      if (options.files.size() > 1) std::printf("== %s (%s)\n", file.c_str(), lang::dialect_name(result.dialect));
      std::fputs(lang::dump_ast(*result.program->ast).c_str(), stdout);
    }
    if (options.dump_folded) print_folded(result);
  }
  return any_error ? exit_failure : exit_success;
}

}  // namespace

Command add_check_command(CLI::App& parent) {
  auto options = std::make_shared<CheckOptions>();
  CLI::App* app = parent.add_subcommand("check", "Parse and type-check ISL shaders and report diagnostics");
  app->footer(
      "Exit status: 0 when every file is valid (warnings allowed), 1 when any file has an error, 2 for usage\n"
      "errors, 3 for an internal error of mpshade. Files named *.islp are isl+ unless --dialect says otherwise.");
  app->add_option("--dialect", options->dialect, "Language: isl (the specification) or isl+ (the extensions)")
      ->check(CLI::IsMember({"isl", "isl+"}));
  app->add_option("-I", options->include_directories, "Folder searched by #include after the including file's")
      ->type_name("DIR")
      ->allow_extra_args(false);
  app->add_flag("--dump-ast", options->dump_ast, "Print the typed syntax tree (types with their data classes)");
  app->add_flag("--dump-folded", options->dump_folded, "Print the uniform expressions folded at compile time");
  app->add_flag("--list-builtins", options->list_builtins, "Print every built-in function signature and exit");
  app->add_option("FILE", options->files, "ISL shader files")->type_name("FILE");
  return Command{app, [options] { return run_check(*options); }};
}

}  // namespace mpshade::cli
