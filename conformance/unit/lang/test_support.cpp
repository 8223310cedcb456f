// Helpers shared by the front-end tests.
#include "conformance/unit/lang/test_support.h"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace mpshade::lang::testing {

FrontEndResult run(const std::string& text, const std::string& name, const FrontEndOptions& options) {
  return parse_and_check_source(name, text, options);
}

namespace {

std::string render(const FrontEndResult& result, const Diagnostic& diagnostic) {
  const char* severity = diagnostic.severity == Severity::error     ? "error"
                         : diagnostic.severity == Severity::warning ? "warning"
                                                                    : "note";
  if (!diagnostic.range.valid()) return std::string(severity) + ": " + diagnostic.message;
  std::string file = std::filesystem::path(result.sources->file(diagnostic.range.begin.file).path).filename().string();
  return file + ":" + std::to_string(diagnostic.range.begin.line) + ":" +
         std::to_string(diagnostic.range.begin.column) + ": " + severity + ": " + diagnostic.message;
}

}  // namespace

std::vector<std::string> compact(const FrontEndResult& result) {
  std::vector<std::string> lines;
  for (const Diagnostic& diagnostic : result.diagnostics->all()) {
    lines.push_back(render(result, diagnostic));
    for (const Diagnostic& note : diagnostic.notes) lines.push_back(render(result, note));
  }
  return lines;
}

std::vector<std::string> messages(const FrontEndResult& result) {
  std::vector<std::string> lines;
  for (const Diagnostic& diagnostic : result.diagnostics->all()) lines.push_back(diagnostic.message);
  return lines;
}

std::string read_file(const std::string& path) {
  std::ifstream stream(path, std::ios::binary);
  std::ostringstream contents;
  contents << stream.rdbuf();
  return contents.str();
}

}  // namespace mpshade::lang::testing
