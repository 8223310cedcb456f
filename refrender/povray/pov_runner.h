// Runs POV-Ray headless on one scene description and returns the image it rendered.
//
// Every run gets a fresh temporary folder (under std::filesystem::temp_directory_path()) that is also
// POV-Ray's working directory and HOME (POV-Ray wants a writable ~/.povray, and its default I/O policy
// only lets a scene read and write the working directory): the scene file, the input files, the output
// EXR and POV-Ray's log live there and nowhere else, and the folder is removed when the run ends. The
// options are fixed (refrender/POVRAY.md, "Runner"): one ray per pixel centre (no anti-aliasing), half-float
// OpenEXR output with alpha, the exact size, no display, no preview, one worker thread, full quality.
#pragma once

#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/image/image.h"

namespace mpshade::reference::povray {

// POV-Ray could not be started, failed, timed out or wrote no readable image. The message says which,
// with POV-Ray's own error lines when it printed any, and what to do.
class PovRayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PovRenderRequest {
  std::string scene_text;  // the .pov scene description (pov_export.h writes one)
  int width = 64;
  int height = 64;
  // Files the scene reads (image maps), copied into the temporary folder under their file name; the
  // scene refers to them by that bare name.
  std::vector<std::filesystem::path> input_files;
  std::chrono::milliseconds timeout{60'000};
  std::string executable = "povray";  // looked up on PATH
};

struct PovRendering {
  image::Image image;  // linear RGBA, top row first; alpha 0 where no object was hit
  std::string log;     // everything POV-Ray printed (stdout, then stderr)
  double seconds = 0;  // wall time of the povray process
};

// The exact command-line options of every run, after the executable (the scene is scene.pov and the
// output image.exr inside the temporary folder).
std::vector<std::string> povray_arguments(int width, int height);

// Renders request.scene_text with POV-Ray. Throws PovRayError on any failure.
PovRendering render_with_povray(const PovRenderRequest& request);

}  // namespace mpshade::reference::povray
