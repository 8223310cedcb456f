// libFuzzer target for the shader test file reader (core/testfile): any bytes must give file:line:col errors,
// never a crash, a hang, an internal error or an escaping exception. Also checks the round trip the corpus
// generator relies on: a file that reads without errors, written back by format_test_file, reads back to the
// same canonical text.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <variant>

#include "core/support/internal_error.h"
#include "core/support/user_error.h"
#include "core/testfile/test_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mpshade::testfile;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    auto result = parse_test_file("fuzz.shader_test", text);
    if (auto* failure = std::get_if<ReadFailure>(&result)) {
      (void)failure->render();
      return 0;
    }
    const TestFile& test = std::get<TestFile>(result);
    const std::string written = format_test_file(test);
    auto again = parse_test_file("fuzz.shader_test", written);
    if (auto* failure = std::get_if<ReadFailure>(&again)) {
      std::fprintf(stderr, "round trip failed:\n--- input\n%s\n--- written\n%s\n--- errors\n%s", text.c_str(),
                   written.c_str(), failure->render().c_str());
      std::abort();
    }
    if (format_test_file(std::get<TestFile>(again)) != written) {
      std::fprintf(stderr, "round trip changed the canonical text:\n--- written\n%s\n--- rewritten\n%s",
                   written.c_str(), format_test_file(std::get<TestFile>(again)).c_str());
      std::abort();
    }
    try {
      (void)scene_request(test);
    } catch (const mpshade::UserError&) {
      // A scene the reader accepted but the scene model refuses: an input error with a message, allowed.
    }
  } catch (const mpshade::InternalError& error) {
    std::fprintf(stderr, "internal error: %s\n", error.what());
    std::abort();
  }
  return 0;
}
