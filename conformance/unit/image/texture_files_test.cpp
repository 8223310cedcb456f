// Texture names resolve to built-ins first, then to files in the texture folder, bottom row first.
#include "core/textures/texture_files.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/image/image.h"
#include "core/image/image_io.h"

namespace mpshade::textures {
namespace {

TEST(TextureFiles, BuiltinsWinAndUnknownNamesAreNotFound) {
  scene::TextureResolver resolve = texture_resolver("");
  EXPECT_EQ(resolve("ramp")->width, 4096);
  EXPECT_FALSE(resolve("wood"));
}

TEST(TextureFiles, ExrInTheFolderIsReadBottomRowFirst) {
  std::filesystem::path folder = std::filesystem::temp_directory_path() / "mpshade-texture-files-test";
  std::filesystem::create_directories(folder);
  image::Image picture(2, 2);
  picture.at(0, 0) = {1, 0, 0, 1};  // top left: red
  picture.at(1, 1) = {0, 0, 1, 1};  // bottom right: blue
  image::write_exr(picture, folder / "wood.exr");
  scene::TextureResolver resolve = texture_resolver(folder.string());
  std::optional<scene::TextureImage> wood = resolve("wood");
  ASSERT_TRUE(wood);
  EXPECT_EQ(wood->at(0, 1)[0], 1.0f);  // row 1 is the top row: red at column 0
  EXPECT_EQ(wood->at(1, 0)[2], 1.0f);  // row 0 is the bottom row: blue at column 1
  EXPECT_FALSE(resolve("../wood"));    // names are not paths
  std::filesystem::remove_all(folder);
}

TEST(TextureFiles, UnreadableFileIsAnErrorNamingIt) {
  std::filesystem::path folder = std::filesystem::temp_directory_path() / "mpshade-texture-files-bad";
  std::filesystem::create_directories(folder);
  {
    std::FILE* f = std::fopen((folder / "broken.png").c_str(), "w");
    std::fputs("not a png", f);
    std::fclose(f);
  }
  scene::TextureResolver resolve = texture_resolver(folder.string());
  try {
    resolve("broken");
    FAIL() << "a broken file was accepted";
  } catch (const image::ImageFileError& error) {
    EXPECT_NE(std::string(error.what()).find("broken.png"), std::string::npos) << error.what();
  }
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace mpshade::textures
