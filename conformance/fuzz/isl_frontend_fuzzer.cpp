// libFuzzer target for the whole front end: any bytes must give diagnostics, never a crash, a hang,
// an internal error or an escaping exception. Also checks a round-trip property: a program that
// checks without errors, printed back as ISL, checks without errors again.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/lang/ast_printer.h"
#include "core/lang/frontend.h"
#include "core/lang/source_printer.h"
#include "core/support/internal_error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mpshade::lang;
  if (size == 0) return 0;
  // The first byte picks the dialect, so both are explored from one corpus.
  std::string name = (data[0] & 1) ? "fuzz.islp" : "fuzz.isl";
  std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  FrontEndOptions options;
  options.uniforms.step_budget = 20000;  // keep each input fast
  try {
    FrontEndResult result = parse_and_check_source(name, text, options);
    std::string rendered = result.diagnostics->render_all();
    if (!result.program) return 0;
    std::string dump = dump_ast(*result.program->ast);
    if (!result.ok()) return 0;
    std::string printed = print_isl(*result.program->ast);
    FrontEndResult again = parse_and_check_source(name, printed, options);
    if (!again.ok()) {
      std::fprintf(stderr, "round trip failed:\n--- input\n%s\n--- printed\n%s\n--- diagnostics\n%s", text.c_str(),
                   printed.c_str(), again.diagnostics->render_all().c_str());
      std::abort();
    }
  } catch (const mpshade::InternalError& error) {
    std::fprintf(stderr, "internal error: %s\n", error.what());
    std::abort();
  }
  return 0;
}
