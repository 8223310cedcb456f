// The OpenImageIO reader module: decodes every format OpenImageIO reads (TIFF, JPEG, HDR, ...) for read_image.
// Built as a shared object of its own and loaded on first use (oiio_reader_module.h).
#include "core/image/oiio_reader_module.h"

#include <OpenImageIO/imageio.h>

#include <memory>
#include <string>
#include <type_traits>

namespace {

using mpshade::image::SampleStorage;

SampleStorage storage_of(const OIIO::TypeDesc& type) {
  switch (type.basetype) {
    case OIIO::TypeDesc::UINT8: return SampleStorage::unorm8;
    case OIIO::TypeDesc::UINT16: return SampleStorage::unorm16;
    case OIIO::TypeDesc::HALF: return SampleStorage::binary16;
    case OIIO::TypeDesc::FLOAT: return SampleStorage::binary32;
    default: return SampleStorage::other;
  }
}

}  // namespace

extern "C" __attribute__((visibility("default"))) bool mpshade_oiio_decode_v1(
    const std::string& path, const mpshade::image::DecodedSizeCheck& check_size,
    mpshade::image::DecodedSamples& decoded, std::string& problem) {
  // Alpha is a channel like the others in mpshade (never premultiplied): ask readers of formats with
  // unassociated alpha to return the stored values instead of multiplying RGB by alpha.
  OIIO::ImageSpec hints;
  hints.attribute("oiio:UnassociatedAlpha", 1);
  std::unique_ptr<OIIO::ImageInput> input = OIIO::ImageInput::open(path, &hints);
  if (!input) {
    problem = OIIO::geterror();
    return false;
  }
  const OIIO::ImageSpec& spec = input->spec();
  if (spec.width <= 0 || spec.height <= 0) {
    problem = "it has no pixels";
    return false;
  }
  check_size(spec.width, spec.height, spec.nchannels);
  decoded.width = spec.width;
  decoded.height = spec.height;
  for (int channel = 0; channel < spec.nchannels; ++channel)
    decoded.channel_names.emplace_back(spec.channel_name(channel));
  decoded.alpha_channel = spec.alpha_channel;
  // A file may store each channel differently; the widest one decides.
  OIIO::TypeDesc stored = spec.format;
  for (const OIIO::TypeDesc& channel_format : spec.channelformats) {
    if (channel_format.size() > stored.size()) stored = channel_format;
  }
  decoded.storage = storage_of(stored);
  const std::string colour_space = spec.get_string_attribute("oiio:ColorSpace");
  decoded.declares_linear = colour_space == "Linear" || colour_space == "linear" || colour_space == "scene_linear";
  if (spec.nchannels < 1 || spec.nchannels > 4) return true;  // read_image refuses it by its channel count
  decoded.samples.resize(static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(spec.height) *
                         static_cast<std::size_t>(spec.nchannels));
  if (!input->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, decoded.samples.data())) {
    problem = "cannot read its pixels: " + input->geterror();
    return false;
  }
  return true;
}

static_assert(std::is_same_v<decltype(mpshade_oiio_decode_v1), mpshade::image::OiioDecodeFunction>,
              "the module's entry point must have the type read_image calls it through");
