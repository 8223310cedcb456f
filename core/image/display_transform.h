// The OpenColorIO display transform: scene-linear values → sRGB display code values in [0,1].
//
// The configuration is core/image/ocio/config.ocio, compiled into the binary so that mpshade works from
// any directory; as in every OpenColorIO tool, the environment variable $OCIO, when set and non-empty,
// names a configuration file to use instead. The transform goes from the config's scene_linear role to
// its default display and that display's default view. With the shipped config that is: clamp to [0,1],
// then the sRGB encoding of IEC 61966-2-1 (srgb.h gives the same function in closed form).
#pragma once

#include <memory>
#include <string>

#include "core/image/image.h"

namespace mpshade::image {

class DisplayTransform {
 public:
  // Loads the configuration ($OCIO or the shipped one). Throws ImageFileError when $OCIO names a
  // configuration OpenColorIO cannot load, or one without the scene_linear role or a display.
  DisplayTransform();
  ~DisplayTransform();
  DisplayTransform(const DisplayTransform&) = delete;
  DisplayTransform& operator=(const DisplayTransform&) = delete;

  // The process-wide transform, loaded on first use.
  static const DisplayTransform& instance();

  // Display code values (sRGB-encoded, what a PNG stores) of scene-linear RGB; alpha is left untouched.
  Image apply(const Image& scene_linear) const;

  // E.g. "mpshade built-in config, scene_linear → sRGB / Standard" or "$OCIO=/path, ...".
  const std::string& description() const { return description_; }

 private:
  struct Processor;
  std::unique_ptr<Processor> processor_;
  std::string description_;
};

}  // namespace mpshade::image
