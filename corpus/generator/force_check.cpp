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

std::vector<conformance::lint::Finding> ForceCheck::findings(const Case& test) {
  const std::string text = testfile::format_test_file(test.file);
  auto parsed = testfile::parse_test_file(test.slug + ".shader_test", text);
  if (const auto* failure = std::get_if<testfile::ReadFailure>(&parsed))
    MPSHADE_UNREACHABLE("the generator wrote a test file its reader refuses:\n" + failure->render());
  const testfile::TestFile& file = std::get<testfile::TestFile>(parsed);
  auto rendered = reference::render_reference(testfile::scene_request(file), {}, conformance::builtin_textures_only());
  if (const auto* failure = std::get_if<reference::ReferenceFailure>(&rendered))
    MPSHADE_UNREACHABLE("the reference cannot render a generated test (" + test.slug + "):\n" + failure->messages);
  image::Image reference = std::get<reference::ReferenceRendering>(rendered).rendering.to_image();
  conformance::lint::Options options;
  options.strict = true;
  return conformance::lint::lint_test(file, test.slug, reference, options, state_->flip);
}

}  // namespace mpshade::corpus
