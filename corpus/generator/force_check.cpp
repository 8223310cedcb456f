// Lints one generated test against its rendered fp64 reference (force_check.h).
#include "corpus/generator/force_check.h"

#include "conformance/runner/case_runner.h"
#include "core/gl/offscreen_context.h"
#include "core/support/internal_error.h"
#include "refrender/reference_render.h"

namespace mpshade::corpus {

struct ForceCheck::State {
  gl::OffscreenContext context;  // the reference renders on the GL G-buffer, as the runner's does
  metrics::FlipEvaluator flip;
};

ForceCheck::ForceCheck() : state_(std::make_unique<State>()) {}
ForceCheck::~ForceCheck() = default;

namespace {
testfile::TestFile read_back(const Case& test) {
  auto parsed = testfile::parse_test_file(test.slug + ".shader_test", testfile::format_test_file(test.file));
  if (const auto* failure = std::get_if<testfile::ReadFailure>(&parsed))
    MPSHADE_UNREACHABLE("the generator wrote a test file its reader refuses:\n" + failure->render());
  return std::get<testfile::TestFile>(std::move(parsed));
}
image::Image render(const testfile::TestFile& file, const std::string& slug) {
  auto rendered = reference::render_reference(testfile::scene_request(file), {}, conformance::builtin_textures_only());
  if (const auto* failure = std::get_if<reference::ReferenceFailure>(&rendered))
    MPSHADE_UNREACHABLE("the reference cannot render a generated test (" + slug + "):\n" + failure->messages);
  return std::get<reference::ReferenceRendering>(rendered).rendering.to_image();
}
}  // namespace

image::Image ForceCheck::reference(const Case& test) { return render(read_back(test), test.slug); }

std::vector<conformance::lint::Finding> ForceCheck::findings(const Case& test) {
  const testfile::TestFile file = read_back(test);
  conformance::lint::Options options;
  options.strict = true;
  return conformance::lint::lint_test(file, test.slug, render(file, test.slug), options, state_->flip);
}

ForceCheck& force_check() {
  static ForceCheck check;
  return check;
}

}  // namespace mpshade::corpus
