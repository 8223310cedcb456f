// Writing OpenEXR files with the OpenEXR library itself (not OpenImageIO): RGBA binary32, values exactly
// as given, NaN and infinity included. Kept apart from image_io.h so that a program which only writes
// EXR (the conformance runner, thousands of short processes) does not load OpenImageIO and the ~250
// libraries it brings, which cost about 0.4 s per process start on this machine.
//
// Writing is atomic: the file is written under a temporary name in the destination folder and renamed
// over the destination only when complete, so a reader never sees a half-written image.
#pragma once

#include <filesystem>

#include "core/image/image.h"

namespace mpshade::image {

// Writes RGBA binary32 OpenEXR (ZIP-compressed scanlines). Throws ImageFileError (image_io.h) naming the
// file when it cannot be written.
void write_exr(const Image& image, const std::filesystem::path& path);

}  // namespace mpshade::image
