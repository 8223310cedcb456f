// The OpenColorIO display transform: loads the configuration once and applies scene_linear → display.
#include "core/image/display_transform.h"

#include <OpenColorIO/OpenColorIO.h>

#include <cstdlib>
#include <sstream>
#include <string_view>

#include "core/image/image_io.h"

namespace OCIO = OCIO_NAMESPACE;

namespace mpshade::image {

// The text of core/image/ocio/config.ocio, embedded at build time (core/image/CMakeLists.txt).
extern const std::string_view shipped_ocio_config;

struct DisplayTransform::Processor {
  OCIO::ConstCPUProcessorRcPtr cpu;
};

namespace {

OCIO::ConstConfigRcPtr load_config(std::string& origin) {
  const char* override_path = std::getenv("OCIO");
  if (override_path != nullptr && override_path[0] != '\0') {
    origin = std::string("$OCIO=") + override_path;
    return OCIO::Config::CreateFromFile(override_path);
  }
  origin = "mpshade built-in config (core/image/ocio/config.ocio)";
  std::istringstream text{std::string(shipped_ocio_config)};
  return OCIO::Config::CreateFromStream(text);
}

}  // namespace

DisplayTransform::DisplayTransform() : processor_(std::make_unique<Processor>()) {
  std::string origin;
  try {
    OCIO::ConstConfigRcPtr config = load_config(origin);
    const char* display = config->getDefaultDisplay();
    const char* view = config->getDefaultView(display);
    OCIO::ConstProcessorRcPtr processor =
        config->getProcessor(OCIO::ROLE_SCENE_LINEAR, display, view, OCIO::TRANSFORM_DIR_FORWARD);
    processor_->cpu = processor->getDefaultCPUProcessor();
    description_ = origin + ", scene_linear -> " + display + " / " + view;
  } catch (const OCIO::Exception& error) {
    throw ImageFileError("OpenColorIO display transform from " + origin + ": " + error.what());
  }
}

DisplayTransform::~DisplayTransform() = default;

const DisplayTransform& DisplayTransform::instance() {
  static const DisplayTransform transform;
  return transform;
}

Image DisplayTransform::apply(const Image& scene_linear) const {
  Image display = scene_linear;
  OCIO::PackedImageDesc description(display.channel_data(), display.width(), display.height(), 4);
  processor_->cpu->apply(description);
  // OpenColorIO's CPU path may round alpha through its own arithmetic (7 came back as 6.99999): alpha is
  // coverage, not colour, so it is restored exactly.
  std::span<const Rgba> source = scene_linear.pixels();
  std::span<Rgba> target = display.pixels();
  for (std::size_t index = 0; index < target.size(); ++index) target[index].a = source[index].a;
  return display;
}

}  // namespace mpshade::image
