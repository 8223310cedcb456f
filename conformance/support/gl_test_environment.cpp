// Lazily creates the shared OSMesa context for GoogleTest suites.
#include "conformance/support/gl_test_environment.h"

#include <memory>

namespace mpshade::testing {

gl::OffscreenContext& gl_context() {
  static std::unique_ptr<gl::OffscreenContext> context = std::make_unique<gl::OffscreenContext>();
  return *context;
}

}  // namespace mpshade::testing
