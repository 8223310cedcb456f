// OpenEXR through the OpenEXR library: RGBA binary32 output written atomically, and decoding from memory.
#include "core/image/exr_file.h"

#include <OpenEXR/Iex.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>

#include <algorithm>
#include <cstring>
#include <exception>
#include <string>
#include <utility>
#include <vector>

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

// OpenEXR's input stream over bytes already read (through core/support's bounded reader).
class MemoryInputStream : public Imf::IStream {
 public:
  MemoryInputStream(const std::string& name, std::string_view bytes) : Imf::IStream(name.c_str()), bytes_(bytes) {}
  bool read(char destination[], int n) override {
    if (n < 0 || static_cast<std::size_t>(n) > bytes_.size() - std::min(position_, bytes_.size())) {
      throw IEX_NAMESPACE::InputExc("the file ends early");
    }
    std::memcpy(destination, bytes_.data() + position_, static_cast<std::size_t>(n));
    position_ += static_cast<std::size_t>(n);
    return position_ < bytes_.size();
  }
  uint64_t tellg() override { return position_; }
  void seekg(uint64_t position) override { position_ = static_cast<std::size_t>(position); }

 private:
  std::string_view bytes_;
  std::size_t position_ = 0;
};

// OpenEXR keeps channels sorted by name (A, B, G, R); mpshade's order is R, G, B, A, as OpenImageIO's.
int channel_rank(const std::string& name) {
  if (name == "R") return 0;
  if (name == "G") return 1;
  if (name == "B") return 2;
  if (name == "A") return 4;
  return 3;  // any other name: after the colours, before alpha
}

}  // namespace

bool is_exr(std::string_view bytes) {
  // The magic number 20000630, little-endian (OpenEXR file layout, "Magic Number").
  return bytes.size() >= 4 && static_cast<unsigned char>(bytes[0]) == 0x76 &&
         static_cast<unsigned char>(bytes[1]) == 0x2f && static_cast<unsigned char>(bytes[2]) == 0x31 &&
         static_cast<unsigned char>(bytes[3]) == 0x01;
}

DecodedSamples decode_exr(std::string_view bytes, const std::filesystem::path& path,
                          const DecodedSizeCheck& check_size) {
  DecodedSamples decoded;
  try {
    MemoryInputStream stream(path.string(), bytes);
    Imf::InputFile file(stream);
    const Imath::Box2i window = file.header().dataWindow();
    const long long width = static_cast<long long>(window.max.x) - window.min.x + 1;
    const long long height = static_cast<long long>(window.max.y) - window.min.y + 1;
    std::vector<std::pair<std::string, Imf::PixelType>> channels;
    for (auto channel = file.header().channels().begin(); channel != file.header().channels().end(); ++channel) {
      channels.emplace_back(channel.name(), channel.channel().type);
    }
    std::stable_sort(channels.begin(), channels.end(),
                     [](const auto& a, const auto& b) { return channel_rank(a.first) < channel_rank(b.first); });
    if (width <= 0 || height <= 0 || width > 0x7fffffff || height > 0x7fffffff) {
      throw ImageFileError("'" + path.string() + "' has no pixels (its data window is empty or absurd)");
    }
    check_size(static_cast<int>(width), static_cast<int>(height), static_cast<int>(channels.size()));
    decoded.width = static_cast<int>(width);
    decoded.height = static_cast<int>(height);
    bool any_half = false, any_float = false, any_integer = false;
    for (std::size_t index = 0; index < channels.size(); ++index) {
      decoded.channel_names.push_back(channels[index].first);
      if (channels[index].first == "A") decoded.alpha_channel = static_cast<int>(index);
      any_half |= channels[index].second == Imf::HALF;
      any_float |= channels[index].second == Imf::FLOAT;
      any_integer |= channels[index].second == Imf::UINT;
    }
    decoded.storage = any_integer ? SampleStorage::other
                      : any_float ? SampleStorage::binary32
                      : any_half  ? SampleStorage::binary16
                                  : SampleStorage::other;
    const std::size_t channel_count = channels.size();
    if (channel_count == 0) return decoded;  // read_image refuses it by its channel count
    decoded.samples.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * channel_count);
    // The frame buffer addresses pixel (x, y) of the data window as base + x·xStride + y·yStride, so the base
    // points before the buffer by the window's origin (the OpenEXR manual's "Reading an image file").
    const std::size_t pixel_stride = sizeof(float) * channel_count;
    const std::size_t row_stride = pixel_stride * static_cast<std::size_t>(width);
    Imf::FrameBuffer frame;
    for (std::size_t index = 0; index < channel_count; ++index) {
      char* origin = reinterpret_cast<char*>(decoded.samples.data() + index) -
                     static_cast<std::ptrdiff_t>(window.min.x) * static_cast<std::ptrdiff_t>(pixel_stride) -
                     static_cast<std::ptrdiff_t>(window.min.y) * static_cast<std::ptrdiff_t>(row_stride);
      frame.insert(channels[index].first, Imf::Slice(Imf::FLOAT, origin, pixel_stride, row_stride));
    }
    file.setFrameBuffer(frame);
    file.readPixels(window.min.y, window.max.y);
  } catch (const ImageFileError&) {
    throw;
  } catch (const std::exception& failure) {
    // OpenEXR reports everything as std::exception (Iex::BaseExc); ours are ImageFileError, rethrown above.
    throw ImageFileError("cannot read '" + path.string() + "': " + failure.what());
  }
  return decoded;
}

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
