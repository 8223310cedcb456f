// core/image: the image type, the sRGB functions, reading and atomic writing, and the OCIO display transform.
#include "core/image/image.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "core/image/display_transform.h"
#include "core/image/image_io.h"
#include "core/image/srgb.h"
#include "core/support/internal_error.h"

namespace mpshade::image {
namespace {

namespace fs = std::filesystem;

class ImageFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("mpshade-image-test-" + std::to_string(::getpid()) + "-" +
                                           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }
  fs::path path(const std::string& name) const { return folder_ / name; }
  // Writes raw samples with OpenImageIO directly, as another program would.
  void write_raw(const fs::path& file, int width, int height, int channels, const OIIO::TypeDesc& type,
                 const std::vector<float>& samples) const {
    auto output = OIIO::ImageOutput::create(file.string());
    ASSERT_TRUE(output);
    ASSERT_TRUE(output->open(file.string(), OIIO::ImageSpec(width, height, channels, type)));
    ASSERT_TRUE(output->write_image(OIIO::TypeDesc::FLOAT, samples.data()));
    ASSERT_TRUE(output->close());
  }
  // Writes a PNG with libpng directly, as another program would: `colour_type` and `depth` as PNG names them,
  // rows of packed samples, optional palette, transparency and gAMA chunks.
  void write_png_raw(const fs::path& file, int width, int height, int colour_type, int depth,
                     const std::vector<std::vector<png_byte>>& rows, const std::vector<png_color>& palette = {},
                     const std::vector<png_byte>& transparency = {}, double file_gamma = 0) const {
    FILE* stream = std::fopen(file.c_str(), "wb");
    ASSERT_TRUE(stream);
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(png);
    png_init_io(png, stream);
    png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), depth, colour_type,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    if (!palette.empty()) png_set_PLTE(png, info, palette.data(), static_cast<int>(palette.size()));
    if (!transparency.empty())
      png_set_tRNS(png, info, transparency.data(), static_cast<int>(transparency.size()), nullptr);
    if (file_gamma > 0) png_set_gAMA(png, info, file_gamma);
    png_write_info(png, info);
    for (const std::vector<png_byte>& row : rows) png_write_row(png, row.data());
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    std::fclose(stream);
  }
  std::size_t files_in_folder() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(folder_), fs::directory_iterator()));
  }

  fs::path folder_;
};

TEST(Image, TopRowFirstAndCheckedAccess) {
  Image picture(3, 2, {0.1f, 0.2f, 0.3f, 1});
  picture.at(2, 1) = {1, 2, 3, 4};
  EXPECT_EQ(picture.pixels()[5], (Rgba{1, 2, 3, 4}));  // (x, y) = (2, 1) is index y·width + x
  EXPECT_EQ(picture.channel_data()[5 * 4 + 2], 3.0f);
  EXPECT_THROW(picture.at(3, 0), InternalError);
  EXPECT_THROW(Image(0, 4), InternalError);
}

TEST(Srgb, TransferFunctionsOfIec61966) {
  EXPECT_NEAR(srgb_encode(0.5), 0.7353569831, 1e-10);  // 1.055·0.5^(1/2.4) − 0.055
  EXPECT_NEAR(srgb_decode(0.5), 0.2140411405, 1e-10);  // ((0.5 + 0.055)/1.055)^2.4
  EXPECT_DOUBLE_EQ(srgb_decode(0.04), 0.04 / 12.92);   // linear segment
  EXPECT_DOUBLE_EQ(srgb_encode(0.002), 12.92 * 0.002);
  EXPECT_NEAR(srgb_decode(srgb_encode(0.3)), 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(srgb_decode(1.0), 1.0);
}

TEST(DisplayTransform, ShippedConfigClampsThenEncodesSrgb) {
  unsetenv("OCIO");
  const DisplayTransform transform;
  EXPECT_NE(transform.description().find("built-in"), std::string::npos);
  Image scene(4, 1);
  scene.at(0, 0) = {0.5f, 0.0031308f, 0.18f, 0.25f};
  scene.at(1, 0) = {2.0f, -1.0f, 1.0f, 7.0f};
  scene.at(2, 0) = {0.001f, 0.9f, 0.04f, 1};
  const Image display = transform.apply(scene);
  EXPECT_NEAR(display.at(0, 0).r, srgb_encode(0.5), 1e-5);
  EXPECT_NEAR(display.at(0, 0).g, srgb_encode(0.0031308), 1e-5);
  EXPECT_NEAR(display.at(0, 0).b, srgb_encode(0.18), 1e-5);
  EXPECT_EQ(display.at(0, 0).a, 0.25f);  // alpha untouched
  EXPECT_NEAR(display.at(1, 0).r, 1.0, 1e-6);
  EXPECT_NEAR(display.at(1, 0).g, 0.0, 1e-6);
  EXPECT_EQ(display.at(1, 0).a, 7.0f);
  EXPECT_NEAR(display.at(2, 0).r, srgb_encode(0.001), 1e-5);
  EXPECT_NEAR(display.at(2, 0).g, srgb_encode(0.9), 1e-5);
}

TEST_F(ImageFiles, OcioEnvironmentVariableOverridesTheConfig) {
  // A config whose default view is the identity: $OCIO must win over the shipped one.
  std::ofstream(path("identity.ocio")) << "ocio_profile_version: 2\n"
                                          "roles: {default: linear, scene_linear: linear}\n"
                                          "displays:\n  Plain:\n    - !<View> {name: Same, colorspace: linear}\n"
                                          "colorspaces:\n  - !<ColorSpace> {name: linear, isdata: false}\n";
  setenv("OCIO", path("identity.ocio").c_str(), 1);
  const DisplayTransform transform;
  const Image display = transform.apply(Image(1, 1, {0.5f, 2.0f, -1.0f, 1}));
  EXPECT_EQ(display.at(0, 0), (Rgba{0.5f, 2.0f, -1.0f, 1}));
  EXPECT_NE(transform.description().find("$OCIO="), std::string::npos);
  setenv("OCIO", path("missing.ocio").c_str(), 1);
  EXPECT_THROW(DisplayTransform(), ImageFileError);
  unsetenv("OCIO");
}

TEST_F(ImageFiles, ExrRoundTripKeepsEveryFloat) {
  Image picture(3, 2);
  const float values[] = {0.0f,
                          -0.0f,
                          1e-40f,
                          -2.5f,
                          65504.0f,
                          1e30f,
                          std::numeric_limits<float>::quiet_NaN(),
                          std::numeric_limits<float>::infinity()};
  constexpr std::size_t channel_count = std::size_t{3} * 2 * 4;
  for (std::size_t i = 0; i < channel_count; ++i) {
    const std::size_t repeat = i / 8;  // 0, 1, 2: each value three times, scaled differently
    picture.channel_data()[i] = values[i % 8] * (1.0f + static_cast<float>(repeat));
  }
  write_exr(picture, path("round.exr"));
  const ImageFile file = read_image(path("round.exr"));
  EXPECT_EQ(file.storage, SampleStorage::binary32);
  EXPECT_TRUE(file.scene_linear);
  EXPECT_EQ(file.channel_count, 4);
  ASSERT_EQ(file.image.width(), 3);
  ASSERT_EQ(file.image.height(), 2);
  for (std::size_t i = 0; i < channel_count; ++i) {
    EXPECT_EQ(std::bit_cast<std::uint32_t>(file.image.channel_data()[i]),
              std::bit_cast<std::uint32_t>(picture.channel_data()[i]))
        << i;
  }
}

TEST_F(ImageFiles, PngIsWrittenThroughTheDisplayTransformAndReadBackDecoded) {
  Image picture(2, 1, {0.5f, 0.0f, 1.0f, 1.0f});
  picture.at(1, 0) = {4.0f, -1.0f, 0.2f, 0.5f};
  write_png(picture, path("out.png"));
  const ImageFile file = read_image(path("out.png"));
  EXPECT_EQ(file.storage, SampleStorage::unorm8);
  EXPECT_FALSE(file.scene_linear);
  // 0.5 → sRGB 0.735357 → code round(187.52) = 188 → decoded ((188/255 + 0.055)/1.055)^2.4 = 0.502886.
  EXPECT_NEAR(file.image.at(0, 0).r, 0.502886, 1e-5);
  EXPECT_EQ(file.image.at(0, 0).g, 0.0f);
  EXPECT_EQ(file.image.at(0, 0).b, 1.0f);
  EXPECT_EQ(file.image.at(1, 0).r, 1.0f);  // clamped
  // 0.2 → sRGB 0.484525 → code round(123.55) = 124 → decoded 0.201556.
  EXPECT_NEAR(file.image.at(1, 0).b, srgb_decode(124 / 255.0), 1e-6);
  EXPECT_NEAR(file.image.at(1, 0).b, 0.201556, 1e-6);
  EXPECT_FLOAT_EQ(file.image.at(1, 0).a, 128 / 255.0f);  // alpha 0.5 stored linearly: round(127.5) = 128
}

TEST_F(ImageFiles, WritesLeaveNoTemporaryFilesAndFailuresNameTheFile) {
  write_exr(Image(2, 2), path("a.exr"));
  write_png(Image(2, 2), path("b.png"));
  EXPECT_EQ(files_in_folder(), 2u);
  try {
    write_exr(Image(2, 2), path("no/such/folder/c.exr"));
    FAIL() << "writing into a missing folder succeeded";
  } catch (const ImageFileError& error) {
    EXPECT_NE(std::string(error.what()).find("c.exr"), std::string::npos) << error.what();
  }
  EXPECT_EQ(files_in_folder(), 2u);
}

TEST_F(ImageFiles, ChannelCountsOneToFourAndNoMore) {
  write_raw(path("grey.exr"), 1, 1, 1, OIIO::TypeDesc::HALF, {0.25f});
  const ImageFile grey = read_image(path("grey.exr"));
  EXPECT_EQ(grey.storage, SampleStorage::binary16);
  EXPECT_EQ(grey.image.at(0, 0), (Rgba{0.25f, 0.25f, 0.25f, 1}));
  write_raw(path("grey_alpha.png"), 1, 1, 2, OIIO::TypeDesc::UINT8, {1.0f, 0.6f});
  EXPECT_EQ(read_image(path("grey_alpha.png")).image.at(0, 0), (Rgba{1.0f, 1.0f, 1.0f, 153 / 255.0f}));
  write_raw(path("red_green.exr"), 1, 1, 2, OIIO::TypeDesc::FLOAT, {0.5f, 0.75f});  // channels R, G
  EXPECT_THROW(read_image(path("red_green.exr")), ImageFileError);
  write_raw(path("rgb.png"), 1, 1, 3, OIIO::TypeDesc::UINT16, {1.0f, 0.0f, 1.0f});
  const ImageFile rgb = read_image(path("rgb.png"));
  EXPECT_EQ(rgb.storage, SampleStorage::unorm16);
  EXPECT_EQ(rgb.image.at(0, 0), (Rgba{1, 0, 1, 1}));
  write_raw(path("five.exr"), 1, 1, 5, OIIO::TypeDesc::FLOAT, {1, 2, 3, 4, 5});
  try {
    read_image(path("five.exr"));
    FAIL() << "a five-channel image was accepted";
  } catch (const ImageFileError& error) {
    EXPECT_NE(std::string(error.what()).find("five.exr"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("5 channels"), std::string::npos) << error.what();
  }
}

TEST_F(ImageFiles, UnreadableFilesAreNamed) {
  std::ofstream(path("text.png")) << "not an image";
  for (const char* name : {"missing.exr", "text.png"}) {
    try {
      read_image(path(name));
      FAIL() << name << " was read";
    } catch (const ImageFileError& error) {
      EXPECT_NE(std::string(error.what()).find(name), std::string::npos) << error.what();
    }
  }
}

TEST_F(ImageFiles, PalettePngWithTransparencyAndTwoBitSamples) {
  // Two bits per index, four indices in one byte (PNG packs the leftmost pixel in the high bits): 0b00011011 is
  // pixels 0, 1, 2, 3. Entries 0 and 1 carry tRNS alpha 0 and 51; 2 and 3 are opaque.
  const std::vector<png_color> palette = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {255, 255, 255}};
  write_png_raw(path("palette.png"), 4, 1, PNG_COLOR_TYPE_PALETTE, 2, {{0b00011011}}, palette, {0, 51});
  const ImageFile file = read_image(path("palette.png"));
  EXPECT_EQ(file.storage, SampleStorage::unorm8);
  EXPECT_EQ(file.channel_count, 4);
  EXPECT_EQ(file.image.at(0, 0), (Rgba{1, 0, 0, 0}));
  EXPECT_EQ(file.image.at(1, 0), (Rgba{0, 1, 0, 51 / 255.0f}));
  EXPECT_EQ(file.image.at(2, 0), (Rgba{0, 0, 1, 1}));
  EXPECT_EQ(file.image.at(3, 0), (Rgba{1, 1, 1, 1}));
}

TEST_F(ImageFiles, PngWithGammaOneIsLinearOtherwiseSrgb) {
  // Code 51 = 0.2: kept as 0.2 when gAMA says 1.0 (linear), sRGB-decoded ((0.2 + 0.055)/1.055)^2.4 = 0.0331048
  // when the file says nothing.
  write_png_raw(path("linear.png"), 1, 1, PNG_COLOR_TYPE_GRAY, 8, {{51}}, {}, {}, 1.0);
  write_png_raw(path("plain.png"), 1, 1, PNG_COLOR_TYPE_GRAY, 8, {{51}});
  EXPECT_FLOAT_EQ(read_image(path("linear.png")).image.at(0, 0).g, 0.2f);
  EXPECT_NEAR(read_image(path("plain.png")).image.at(0, 0).g, 0.0331048, 1e-6);
}

TEST_F(ImageFiles, TruncatedPngAndExrAreErrorsNamingTheFile) {
  write_png(Image(16, 16, {0.3f, 0.6f, 0.9f, 1}), path("whole.png"));
  write_exr(Image(16, 16, {0.3f, 0.6f, 0.9f, 1}), path("whole.exr"));
  for (const char* name : {"whole.png", "whole.exr"}) {
    std::string bytes(static_cast<std::size_t>(fs::file_size(path(name))), '\0');
    std::ifstream(path(name), std::ios::binary).read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    for (std::size_t keep : {std::size_t{9}, bytes.size() / 2, bytes.size() - 1}) {
      const fs::path cut = path(std::string("cut_") + std::to_string(keep) + "_" + name);
      std::ofstream(cut, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(keep));
      try {
        read_image(cut);
        FAIL() << cut << " (" << keep << " of " << bytes.size() << " bytes) was read";
      } catch (const ImageFileError& error) {
        EXPECT_NE(std::string(error.what()).find(cut.filename().string()), std::string::npos) << error.what();
      }
    }
  }
}

TEST_F(ImageFiles, TiffIsReadThroughTheOpenImageIoModule) {
  write_raw(path("rgb.tif"), 2, 1, 3, OIIO::TypeDesc::FLOAT, {0.25f, -1.5f, 8.0f, 0.0f, 1e-30f, 0.5f});
  const ImageFile file = read_image(path("rgb.tif"));
  EXPECT_EQ(file.storage, SampleStorage::binary32);
  EXPECT_TRUE(file.scene_linear);
  EXPECT_EQ(file.image.at(0, 0), (Rgba{0.25f, -1.5f, 8.0f, 1}));
  EXPECT_EQ(file.image.at(1, 0), (Rgba{0.0f, 1e-30f, 0.5f, 1}));
}

}  // namespace
}  // namespace mpshade::image
