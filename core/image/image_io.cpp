// Image files through OpenImageIO: decoding to linear RGBA on read, atomic EXR and PNG writes.
#include "core/image/image_io.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/image/display_transform.h"
#include "core/image/srgb.h"
#include "core/support/input_file.h"
#include "core/support/output_file.h"
#include "core/support/resource_limits.h"

namespace mpshade::image {

namespace {

std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

SampleStorage storage_of(const OIIO::TypeDesc& type) {
  switch (type.basetype) {
    case OIIO::TypeDesc::UINT8: return SampleStorage::unorm8;
    case OIIO::TypeDesc::UINT16: return SampleStorage::unorm16;
    case OIIO::TypeDesc::HALF: return SampleStorage::binary16;
    case OIIO::TypeDesc::FLOAT: return SampleStorage::binary32;
    default: return SampleStorage::other;
  }
}

bool is_float_storage(const OIIO::TypeDesc& type) {
  return type.basetype == OIIO::TypeDesc::HALF || type.basetype == OIIO::TypeDesc::FLOAT ||
         type.basetype == OIIO::TypeDesc::DOUBLE;
}

// Integer files are display-referred sRGB unless they declare themselves linear.
bool declares_linear(const OIIO::ImageSpec& spec) {
  std::string colour_space = spec.get_string_attribute("oiio:ColorSpace");
  return colour_space == "Linear" || colour_space == "linear" || colour_space == "scene_linear";
}

// Encodes `channels` (width × height × 4 floats) as `stored_type` in memory, in the format the destination's
// extension names, then writes the bytes through the one checked atomic writer (core/support/output_file.h):
// OpenImageIO's own file output does not report every failed write (a full disk left a truncated PNG).
void write_atomically(const float* channels, int width, int height, const OIIO::TypeDesc& stored_type,
                      const std::string& colour_space, const std::filesystem::path& destination) {
  auto fail = [&](const std::string& why) { throw ImageFileError("cannot write " + quoted(destination) + ": " + why); };
  std::unique_ptr<OIIO::ImageOutput> output = OIIO::ImageOutput::create(destination.string());
  if (!output) fail(OIIO::geterror());
  if (!output->supports("ioproxy")) fail("OpenImageIO cannot encode this format in memory");
  OIIO::Filesystem::IOVecOutput encoded;
  if (!output->set_ioproxy(&encoded)) fail(output->geterror());
  OIIO::ImageSpec spec(width, height, 4, stored_type);
  spec.attribute("oiio:ColorSpace", colour_space);
  spec.attribute("oiio:UnassociatedAlpha", 1);  // our RGB is never premultiplied: store it as given
  if (!output->open(destination.string(), spec)) fail(output->geterror());
  if (!output->write_image(OIIO::TypeDesc::FLOAT, channels)) fail(output->geterror());
  if (!output->close()) fail(output->geterror());
  const std::vector<unsigned char>& bytes = encoded.buffer();
  try {
    write_file_atomically(destination, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  } catch (const UserError& failure) {
    throw ImageFileError(failure.what());  // callers of core/image catch ImageFileError
  }
}

}  // namespace

ImageFile read_image(const std::filesystem::path& path) {
  // Alpha is a channel like the others in mpshade (never premultiplied): ask readers of formats with
  // unassociated alpha (PNG) to return the stored values instead of multiplying RGB by alpha.
  OIIO::ImageSpec hints;
  hints.attribute("oiio:UnassociatedAlpha", 1);
  if (std::optional<std::string> problem = input_file_problem(path))
    throw ImageFileError("cannot read " + quoted(path) + ": " + *problem);
  std::unique_ptr<OIIO::ImageInput> input = OIIO::ImageInput::open(path.string(), &hints);
  if (!input) throw ImageFileError("cannot read " + quoted(path) + ": " + OIIO::geterror());
  const OIIO::ImageSpec& spec = input->spec();
  if (spec.nchannels < 1 || spec.nchannels > 4) {
    throw ImageFileError(quoted(path) + " has " + std::to_string(spec.nchannels) +
                         " channels; mpshade reads 1 (grey), 2 (grey, alpha), 3 (RGB) or 4 (RGBA)");
  }
  if (spec.width <= 0 || spec.height <= 0) throw ImageFileError(quoted(path) + " has no pixels");
  // Two channels are only meaningful as grey + alpha; an EXR with, say, R and G would be misread as that.
  if (spec.nchannels == 2 && spec.alpha_channel != 1) {
    throw ImageFileError(quoted(path) + " has 2 channels (" + std::string(spec.channel_name(0)) + ", " +
                         std::string(spec.channel_name(1)) + ") that are not grey and alpha");
  }
  // EXR may store each channel differently; the widest one decides (a half alpha beside float RGB).
  OIIO::TypeDesc stored = spec.format;
  for (const OIIO::TypeDesc& channel_format : spec.channelformats) {
    if (channel_format.size() > stored.size()) stored = channel_format;
  }

  const int channels = spec.nchannels;
  // The samples as read plus the RGBA image made of them, before either is allocated: a small file can
  // declare a huge image.
  const std::uint64_t pixel_count = static_cast<std::uint64_t>(spec.width) * static_cast<std::uint64_t>(spec.height);
  if (std::optional<std::string> problem = memory_estimate_problem(
          "reading the " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + " image " + quoted(path),
          pixel_count * (sizeof(float) * static_cast<std::uint64_t>(channels) + sizeof(Rgba))))
    throw ImageFileError(*problem);
  std::vector<float> samples(static_cast<std::size_t>(spec.width) * spec.height * channels);
  if (!input->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, samples.data())) {
    throw ImageFileError("cannot read the pixels of " + quoted(path) + ": " + input->geterror());
  }

  ImageFile file;
  file.storage = storage_of(stored);
  file.channel_count = channels;
  file.scene_linear = is_float_storage(stored);
  const bool decode_srgb = !file.scene_linear && !declares_linear(spec);
  auto colour = [&](float sample) { return decode_srgb ? static_cast<float>(srgb_decode(sample)) : sample; };

  file.image = Image(spec.width, spec.height);
  std::span<Rgba> pixels = file.image.pixels();
  for (std::size_t index = 0; index < pixels.size(); ++index) {
    const float* sample = &samples[index * channels];
    Rgba& pixel = pixels[index];
    bool grey = channels <= 2;
    pixel.r = colour(sample[0]);
    pixel.g = grey ? pixel.r : colour(sample[1]);
    pixel.b = grey ? pixel.r : colour(sample[2]);
    // Alpha is coverage, never sRGB-encoded.
    pixel.a = channels == 2 ? sample[1] : channels == 4 ? sample[3] : 1.0f;
  }
  return file;
}

void write_png(const Image& image, const std::filesystem::path& path) {
  Image display = DisplayTransform::instance().apply(image);
  // Quantise ourselves (round to nearest k/255, NaN → 0) so the stored code values do not depend on
  // OpenImageIO's conversion rules.
  for (Rgba& pixel : display.pixels()) {
    for (float* channel : {&pixel.r, &pixel.g, &pixel.b, &pixel.a}) {
      float value = std::isnan(*channel) ? 0.0f : std::fmin(std::fmax(*channel, 0.0f), 1.0f);
      *channel = std::round(value * 255.0f) / 255.0f;
    }
  }
  write_atomically(display.channel_data(), display.width(), display.height(), OIIO::TypeDesc::UINT8, "sRGB", path);
}

}  // namespace mpshade::image
