// RGBA binary32 OpenEXR output through the OpenEXR library, written atomically.
#include "core/image/exr_file.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <unistd.h>

#include <exception>
#include <string>
#include <system_error>

#include "core/image/image_io.h"

namespace mpshade::image {

void write_exr(const Image& image, const std::filesystem::path& path) {
  // The temporary sits next to the destination so the rename cannot cross file systems; the process id
  // keeps two writers of one destination (ctest -j) from sharing a temporary.
  std::filesystem::path temporary = path;
  temporary += ".tmp" + std::to_string(::getpid()) + ".exr";
  try {
    Imf::Header header(image.width(), image.height());
    Imf::FrameBuffer frame;
    const std::size_t pixel_stride = sizeof(Rgba);
    const std::size_t row_stride = pixel_stride * static_cast<std::size_t>(image.width());
    // OpenEXR's Slice takes a non-const base pointer although an output file only reads through it.
    char* base = const_cast<char*>(reinterpret_cast<const char*>(image.channel_data()));
    const char* names[] = {"R", "G", "B", "A"};
    for (int channel = 0; channel < 4; ++channel) {
      header.channels().insert(names[channel], Imf::Channel(Imf::FLOAT));
      frame.insert(names[channel], Imf::Slice(Imf::FLOAT, base + channel * sizeof(float), pixel_stride, row_stride));
    }
    {
      Imf::OutputFile file(temporary.c_str(), header);
      file.setFrameBuffer(frame);
      file.writePixels(image.height());
    }
    std::filesystem::rename(temporary, path);
  } catch (const std::exception& failure) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw ImageFileError("cannot write '" + path.string() + "': " + failure.what());
  }
}

}  // namespace mpshade::image
