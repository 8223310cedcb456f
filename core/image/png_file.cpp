// PNG decoding and 8-bit RGBA encoding through libpng, in memory.
#include "core/image/png_file.h"

#include <png.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "core/image/image_io.h"

namespace mpshade::image {

namespace {

// libpng reports an error by calling a function that must not return. It is given one that throws: the
// exception unwinds through libpng's frames (Debian builds it with unwind tables, as every amd64 C library),
// and the guards below free its structures. setjmp/longjmp would skip our destructors instead.
struct PngFailure {
  std::string message;
};

[[noreturn]] void throw_png_error(png_structp, png_const_charp message) { throw PngFailure{message}; }
void ignore_png_warning(png_structp, png_const_charp) {}

struct MemoryReader {
  std::string_view bytes;
  std::size_t position = 0;
};

void read_from_memory(png_structp png, png_bytep destination, png_size_t length) {
  auto* reader = static_cast<MemoryReader*>(png_get_io_ptr(png));
  if (length > reader->bytes.size() - reader->position) throw PngFailure{"the file ends inside the image data"};
  std::memcpy(destination, reader->bytes.data() + reader->position, length);
  reader->position += length;
}

void append_to_string(png_structp png, png_bytep data, png_size_t length) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), length);
}
void flush_nothing(png_structp) {}

class ReadGuard {
 public:
  ReadGuard() {
    png_ = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, throw_png_error, ignore_png_warning);
    if (png_) info_ = png_create_info_struct(png_);
  }
  ~ReadGuard() { png_destroy_read_struct(&png_, info_ ? &info_ : nullptr, nullptr); }
  ReadGuard(const ReadGuard&) = delete;
  ReadGuard& operator=(const ReadGuard&) = delete;
  png_structp png() const { return png_; }
  png_infop info() const { return info_; }

 private:
  png_structp png_ = nullptr;
  png_infop info_ = nullptr;
};

class WriteGuard {
 public:
  WriteGuard() {
    png_ = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, throw_png_error, ignore_png_warning);
    if (png_) info_ = png_create_info_struct(png_);
  }
  ~WriteGuard() { png_destroy_write_struct(&png_, info_ ? &info_ : nullptr); }
  WriteGuard(const WriteGuard&) = delete;
  WriteGuard& operator=(const WriteGuard&) = delete;
  png_structp png() const { return png_; }
  png_infop info() const { return info_; }

 private:
  png_structp png_ = nullptr;
  png_infop info_ = nullptr;
};

std::vector<std::string> channel_names_of(int channel_count) {
  switch (channel_count) {
    case 1: return {"Y"};
    case 2: return {"Y", "A"};
    case 3: return {"R", "G", "B"};
    default: return {"R", "G", "B", "A"};
  }
}

}  // namespace

bool is_png(std::string_view bytes) {
  return bytes.size() >= 8 && png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) == 0;
}

DecodedSamples decode_png(std::string_view bytes, const std::filesystem::path& path,
                          const DecodedSizeCheck& check_size) {
  auto fail = [&](const std::string& why) -> ImageFileError {
    return ImageFileError("cannot read '" + path.string() + "': " + why);
  };
  ReadGuard guard;
  if (!guard.png() || !guard.info()) throw fail("libpng could not start (out of memory)");
  MemoryReader reader{bytes};
  DecodedSamples decoded;
  try {
    png_set_read_fn(guard.png(), &reader, read_from_memory);
    png_read_info(guard.png(), guard.info());
    const png_uint_32 width = png_get_image_width(guard.png(), guard.info());
    const png_uint_32 height = png_get_image_height(guard.png(), guard.info());
    const int bit_depth = png_get_bit_depth(guard.png(), guard.info());

    // A gAMA of exactly 1.0 (stored as 100000) declares linear values, unless an sRGB or ICC chunk overrides it
    // (PNG 1.2, section 10.5: sRGB and iCCP take precedence over gAMA).
    png_fixed_point gamma = 0;
    const bool has_gamma = png_get_gAMA_fixed(guard.png(), guard.info(), &gamma) != 0;
    const bool has_srgb_or_icc = png_get_valid(guard.png(), guard.info(), PNG_INFO_sRGB) ||
                                 png_get_valid(guard.png(), guard.info(), PNG_INFO_iCCP);
    decoded.declares_linear = has_gamma && gamma == PNG_FP_1 && !has_srgb_or_icc;

    png_set_expand(guard.png());  // palette → RGB, grey below 8 bits → 8 bits, tRNS → an alpha channel
    if (bit_depth == 16) png_set_swap(guard.png());  // PNG is big-endian; read 16-bit samples in host order
    png_set_interlace_handling(guard.png());
    png_read_update_info(guard.png(), guard.info());

    const int channels = png_get_channels(guard.png(), guard.info());
    const int stored_depth = png_get_bit_depth(guard.png(), guard.info());
    check_size(static_cast<int>(std::min<png_uint_32>(width, 0x7fffffff)),
               static_cast<int>(std::min<png_uint_32>(height, 0x7fffffff)), channels);
    decoded.width = static_cast<int>(width);
    decoded.height = static_cast<int>(height);
    decoded.channel_names = channel_names_of(channels);
    decoded.alpha_channel = channels == 2 ? 1 : channels == 4 ? 3 : -1;
    decoded.storage = stored_depth == 16 ? SampleStorage::unorm16 : SampleStorage::unorm8;

    const std::size_t row_bytes = png_get_rowbytes(guard.png(), guard.info());
    std::vector<unsigned char> rows(row_bytes * height);
    std::vector<png_bytep> row_pointers(height);
    for (png_uint_32 row = 0; row < height; ++row) row_pointers[row] = rows.data() + row * row_bytes;
    png_read_image(guard.png(), row_pointers.data());
    // To the IEND chunk: a file cut anywhere, even after the last pixel, is a damaged file, not an image.
    png_read_end(guard.png(), nullptr);

    const std::size_t sample_count = static_cast<std::size_t>(width) * height * static_cast<std::size_t>(channels);
    decoded.samples.resize(sample_count);
    if (stored_depth == 16) {
      for (std::size_t index = 0; index < sample_count; ++index) {
        std::uint16_t code;
        std::memcpy(&code, rows.data() + 2 * index, sizeof code);
        decoded.samples[index] = static_cast<float>(code) / 65535.0f;
      }
    } else {
      for (std::size_t index = 0; index < sample_count; ++index)
        decoded.samples[index] = static_cast<float>(rows[index]) / 255.0f;
    }
  } catch (const PngFailure& failure) {
    throw fail("not a readable PNG (" + failure.message + ")");
  }
  return decoded;
}

std::string encode_png_rgba8(const Image& display_values, const std::filesystem::path& path) {
  WriteGuard guard;
  if (!guard.png() || !guard.info())
    throw ImageFileError("cannot write '" + path.string() + "': libpng could not start");
  const auto width = static_cast<std::size_t>(display_values.width());
  std::vector<unsigned char> row(width * 4);
  std::string bytes;
  try {
    png_set_write_fn(guard.png(), &bytes, append_to_string, flush_nothing);
    png_set_IHDR(guard.png(), guard.info(), static_cast<png_uint_32>(display_values.width()),
                 static_cast<png_uint_32>(display_values.height()), 8, PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    // The sRGB chunk (with the gAMA and cHRM chunks PNG recommends beside it): the values are display-encoded.
    png_set_sRGB_gAMA_and_cHRM(guard.png(), guard.info(), PNG_sRGB_INTENT_PERCEPTUAL);
    png_write_info(guard.png(), guard.info());
    for (int y = 0; y < display_values.height(); ++y) {
      const float* samples = display_values.channel_data() + static_cast<std::size_t>(y) * width * 4;
      for (std::size_t index = 0; index < width * 4; ++index) {
        const float value = samples[index] > 0.0f ? std::min(samples[index], 1.0f) : 0.0f;  // NaN → 0
        row[index] = static_cast<unsigned char>(value * 255.0f + 0.5f);
      }
      png_write_row(guard.png(), row.data());
    }
    png_write_end(guard.png(), nullptr);
  } catch (const PngFailure& failure) {
    throw ImageFileError("cannot write '" + path.string() + "': " + failure.message);
  }
  return bytes;
}

}  // namespace mpshade::image
