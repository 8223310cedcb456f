// What every image decoder hands to read_image (image_io.h): the samples as stored, converted to floats, and the
// facts read_image needs to interpret them. Three decoders fill it: PNG through libpng (png_file.h), OpenEXR
// through the OpenEXR library (exr_file.h), every other format through OpenImageIO, which lives in a module
// loaded on first use (oiio_reader_module.cpp). Why three: linking OpenImageIO costs every process start about
// 0.5 s on this machine (it brings ~250 libraries whose symbols the dynamic loader resolves), and PNG and EXR
// are nearly every file mpshade reads or writes. The interpretation (channel rules, sRGB decoding) is written
// once, in read_image; decoders only decode.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace mpshade::image {

// How the samples of a file were stored: decides whether it is scene-linear and which ULP applies.
enum class SampleStorage { unorm8, unorm16, binary16, binary32, other };

struct DecodedSamples {
  int width = 0;
  int height = 0;
  std::vector<std::string> channel_names;        // one per stored channel, in the order of `samples`
  int alpha_channel = -1;                        // index into channel_names, or -1 when no channel is alpha
  SampleStorage storage = SampleStorage::other;  // the widest channel's storage
  bool declares_linear = false;                  // an integer-stored file that says its values are linear, not sRGB
  std::vector<float> samples;  // width × height × channel count, top row first, channels interleaved
};

// Called by a decoder once it knows the image's size and channel count, before it allocates anything for the
// pixels (a small file can declare a huge image). Throws ImageFileError when the image cannot be read.
using DecodedSizeCheck = std::function<void(int width, int height, int channel_count)>;

}  // namespace mpshade::image
