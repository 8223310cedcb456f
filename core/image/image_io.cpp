// Image files: reading any format to linear RGBA (PNG and OpenEXR decoded directly, the rest through the
// OpenImageIO module), and the atomic PNG write through the display transform.
#include "core/image/image_io.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cmath>
#include <mutex>
#include <string>
#include <vector>

#include "core/image/display_transform.h"
#include "core/image/oiio_reader_module.h"
#include "core/image/png_file.h"
#include "core/image/srgb.h"
#include "core/support/input_file.h"
#include "core/support/output_file.h"
#include "core/support/resource_limits.h"

#ifndef MPSHADE_MODULE_DIRECTORY
#error "core/image/CMakeLists.txt defines MPSHADE_MODULE_DIRECTORY, the build's folder of loadable modules"
#endif

namespace mpshade::image {

namespace {

std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

// The folder of the running executable, from /proc/self/exe (empty if unknown).
std::filesystem::path executable_folder() {
  std::error_code error;
  std::filesystem::path executable = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::filesystem::path() : executable.parent_path();
}

// The OpenImageIO module's entry point, loaded once per process. Looked for beside the executable (bin/../lib,
// so a copied build tree works) and then in the folder it was built into. Throws ImageFileError naming the
// file being read when the module cannot be loaded: that is a broken installation, which the user can repair.
OiioDecodeFunction* oiio_decoder(const std::filesystem::path& reading) {
  static std::once_flag once;
  static OiioDecodeFunction* decoder = nullptr;
  static std::string load_problem;
  std::call_once(once, [] {
    std::vector<std::filesystem::path> candidates;
    if (std::filesystem::path folder = executable_folder(); !folder.empty())
      candidates.push_back(folder.parent_path() / "lib" / oiio_reader_module_file);
    candidates.push_back(std::filesystem::path(MPSHADE_MODULE_DIRECTORY) / oiio_reader_module_file);
    for (const std::filesystem::path& candidate : candidates) {
      void* module = dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!module) {
        load_problem += std::string(load_problem.empty() ? "" : "; ") + dlerror();
        continue;
      }
      decoder = reinterpret_cast<OiioDecodeFunction*>(dlsym(module, oiio_reader_entry_point));
      if (decoder) return;  // the module stays loaded for the life of the process
      load_problem += "; " + candidate.string() + " has no entry point " + oiio_reader_entry_point;
    }
  });
  if (!decoder) {
    throw ImageFileError("cannot read " + quoted(reading) +
                         ": it is neither PNG nor OpenEXR, and the OpenImageIO reader module that reads other formats "
                         "could not be loaded (" +
                         load_problem + "); rebuild mpshade, or convert the file to EXR or PNG");
  }
  return decoder;
}

DecodedSamples decode_file(const std::filesystem::path& path, const DecodedSizeCheck& check_size) {
  // The first bytes decide, not the extension: a PNG named .tex is a PNG.
  std::string bytes;
  if (std::optional<std::string> problem = read_input_file(path, bytes))
    throw ImageFileError("cannot read " + quoted(path) + ": " + *problem);
  if (is_png(bytes)) return decode_png(bytes, path, check_size);
  if (is_exr(bytes)) return decode_exr(bytes, path, check_size);
  bytes.clear();
  bytes.shrink_to_fit();
  DecodedSamples decoded;
  std::string problem;
  if (!oiio_decoder(path)(path.string(), check_size, decoded, problem))
    throw ImageFileError("cannot read " + quoted(path) + ": " + problem);
  return decoded;
}

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

}  // namespace

ImageFile read_image(const std::filesystem::path& path) {
  const DecodedSizeCheck check_size = [&](int width, int height, int channels) {
    if (width <= 0 || height <= 0) throw ImageFileError(quoted(path) + " has no pixels");
    if (channels < 1 || channels > 4) {
      throw ImageFileError(quoted(path) + " has " + std::to_string(channels) +
                           " channels; mpshade reads 1 (grey), 2 (grey, alpha), 3 (RGB) or 4 (RGBA)");
    }
    // The samples as decoded plus the RGBA image made of them, before either is allocated.
    const std::uint64_t pixel_count = static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height);
    if (std::optional<std::string> problem = memory_estimate_problem(
            "reading the " + std::to_string(width) + "x" + std::to_string(height) + " image " + quoted(path),
            pixel_count * (sizeof(float) * static_cast<std::uint64_t>(channels) + sizeof(Rgba))))
      throw ImageFileError(*problem);
  };
  DecodedSamples decoded = decode_file(path, check_size);
  const int channels = static_cast<int>(decoded.channel_names.size());
  check_size(decoded.width, decoded.height, channels);  // a decoder that skipped the check is still held to it
  // Two channels are only meaningful as grey + alpha; an EXR with, say, R and G would be misread as that.
  if (channels == 2 && decoded.alpha_channel != 1) {
    throw ImageFileError(quoted(path) + " has 2 channels (" + joined(decoded.channel_names) +
                         ") that are not grey and alpha");
  }

  ImageFile file;
  file.storage = decoded.storage;
  file.channel_count = channels;
  file.scene_linear = decoded.storage == SampleStorage::binary16 || decoded.storage == SampleStorage::binary32;
  // Integer files are display-referred sRGB unless they declare themselves linear.
  const bool decode_srgb = !file.scene_linear && !decoded.declares_linear;
  auto colour = [&](float sample) { return decode_srgb ? static_cast<float>(srgb_decode(sample)) : sample; };

  file.image = Image(decoded.width, decoded.height);
  std::span<Rgba> pixels = file.image.pixels();
  for (std::size_t index = 0; index < pixels.size(); ++index) {
    const float* sample = &decoded.samples[index * static_cast<std::size_t>(channels)];
    Rgba& pixel = pixels[index];
    const bool grey = channels <= 2;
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
  // Quantise here (round to nearest k/255, NaN → 0) so the stored code values follow one stated rule.
  for (Rgba& pixel : display.pixels()) {
    for (float* channel : {&pixel.r, &pixel.g, &pixel.b, &pixel.a}) {
      float value = std::isnan(*channel) ? 0.0f : std::fmin(std::fmax(*channel, 0.0f), 1.0f);
      *channel = std::round(value * 255.0f) / 255.0f;
    }
  }
  const std::string bytes = encode_png_rgba8(display, path);
  try {
    write_file_atomically(path, bytes);
  } catch (const UserError& failure) {
    throw ImageFileError(failure.what());  // callers of core/image catch ImageFileError
  }
}

}  // namespace mpshade::image
