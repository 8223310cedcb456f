// RGBA binary32 OpenEXR output through the OpenEXR library, written atomically.
#include "core/image/exr_file.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfOutputFile.h>

#include <algorithm>
#include <exception>
#include <string>

#include "core/image/image_io.h"
#include "core/support/output_file.h"

namespace mpshade::image {

namespace {

// OpenEXR's output stream into memory: the file is encoded whole before a byte reaches the disk, and the disk
// write is the one checked atomic writer's (core/support/output_file.h).
class MemoryStream : public Imf::OStream {
 public:
  explicit MemoryStream(const std::string& name) : Imf::OStream(name.c_str()) {}
  void write(const char c[], int n) override {
    if (position_ + static_cast<std::size_t>(n) > bytes_.size()) bytes_.resize(position_ + static_cast<std::size_t>(n));
    std::copy(c, c + n, bytes_.begin() + static_cast<std::ptrdiff_t>(position_));
    position_ += static_cast<std::size_t>(n);
  }
  uint64_t tellp() override { return position_; }
  void seekp(uint64_t position) override { position_ = static_cast<std::size_t>(position); }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
  std::size_t position_ = 0;
};

}  // namespace

void write_exr(const Image& image, const std::filesystem::path& path) {
  MemoryStream stream(path.string());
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
    Imf::OutputFile file(stream, header);
    file.setFrameBuffer(frame);
    file.writePixels(image.height());
  } catch (const std::exception& failure) {
    // OpenEXR reports everything as std::exception (Iex::BaseExc); nothing of ours is thrown in this block.
    throw ImageFileError("cannot write '" + path.string() + "': " + failure.what());
  }
  try {
    write_file_atomically(path, stream.bytes());
  } catch (const UserError& failure) {
    throw ImageFileError(failure.what());  // callers of core/image catch ImageFileError
  }
}

}  // namespace mpshade::image
