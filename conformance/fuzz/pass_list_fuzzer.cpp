// libFuzzer target for the pass-list reader (core/pass/pass_list_reader.h): any bytes must read as programs or give
// an error at a line and column of the input, never a crash, a hang, an internal error or an escaping exception.
// Also checks the reader's promise: a list that reads, written again (format_pass_list), reads back and writes the
// same text. Seeds: conformance/fuzz/pass_list_seeds (lists of every target written by `mpshade compile -o`).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <variant>

#include "core/pass/pass_list_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mpshade::pass;
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto result = read_pass_list(text);
  if (const auto* error = std::get_if<PassListError>(&result)) {
    const long lines = std::count(text.begin(), text.end(), '\n') + 1;
    if (error->line < 1 || error->line > lines || error->column < 1 || error->message.empty()) {
      std::fprintf(stderr, "error outside the input: %d:%d: %s\n", error->line, error->column, error->message.c_str());
      std::abort();
    }
    return 0;
  }
  const std::string written = format_pass_list(std::get<std::vector<RunnableProgram>>(result));
  auto again = read_pass_list(written);
  if (const auto* error = std::get_if<PassListError>(&again)) {
    std::fprintf(stderr, "round trip failed at %d:%d: %s\n--- written\n%s", error->line, error->column,
                 error->message.c_str(), written.c_str());
    std::abort();
  }
  const std::string rewritten = format_pass_list(std::get<std::vector<RunnableProgram>>(again));
  if (rewritten != written) {
    std::fprintf(stderr, "round trip changed the text:\n--- written\n%s\n--- rewritten\n%s", written.c_str(),
                 rewritten.c_str());
    std::abort();
  }
  return 0;
}
