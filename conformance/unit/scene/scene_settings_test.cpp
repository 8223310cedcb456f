// The textual scene settings accept exactly the documented spellings and explain every rejection.
#include "core/scene/scene_settings.h"

#include <gtest/gtest.h>

namespace mpshade::scene {
namespace {

template <typename T>
std::string error_of(const Parsed<T>& parsed) {
  const std::string* error = std::get_if<std::string>(&parsed);
  return error ? *error : "";
}

TEST(SceneSettings, ImageSize) {
  ImageSize size = std::get<ImageSize>(parse_image_size("640x48"));
  EXPECT_EQ(size.width, 640);
  EXPECT_EQ(size.height, 48);
  for (const char* bad : {"64", "64x", "x64", "0x64", "64x99999", "64x64x1", "-3x4", "6.5x4", "64 x 64", ""})
    EXPECT_NE(error_of(parse_image_size(bad)).find("WIDTHxHEIGHT"), std::string::npos) << bad;
}

TEST(SceneSettings, ParameterSetting) {
  ParameterSetting p = std::get<ParameterSetting>(parse_parameter_setting("edge=.25"));
  EXPECT_EQ(p.name, "edge");
  EXPECT_EQ(p.value, ".25");
  EXPECT_EQ(std::get<ParameterSetting>(parse_parameter_setting("tx=noise=x")).value, "noise=x");
  EXPECT_NE(error_of(parse_parameter_setting("edge")).find("NAME=VALUE"), std::string::npos);
  EXPECT_NE(error_of(parse_parameter_setting("=1")).find("NAME=VALUE"), std::string::npos);
  EXPECT_NE(error_of(parse_parameter_setting("2x=1")).find("not an identifier"), std::string::npos);
  EXPECT_NE(error_of(parse_parameter_setting("x=")).find("no value"), std::string::npos);
}

TEST(SceneSettings, Geometry) {
  EXPECT_EQ(std::get<GeometryKind>(parse_geometry_setting("torus")), GeometryKind::torus);
  EXPECT_EQ(error_of(parse_geometry_setting("teapot")),
            "unknown geometry 'teapot'; choose one of quad, plane, sphere, torus, cube, cylinder");
}

TEST(SceneSettings, Lights) {
  Light distant = std::get<Light>(parse_light_setting("distant:0,0,2"));
  EXPECT_EQ(distant.kind, LightKind::distant);
  EXPECT_NEAR(distant.shadermatrix[2][2], 1, 1e-15);  // direction normalised into shadermatrix[2]
  Light point = std::get<Light>(parse_light_setting("point:1,2,3:0.5,0.25,1"));
  EXPECT_EQ(point.kind, LightKind::point);
  EXPECT_EQ(point.shadermatrix[3][1], 2);
  EXPECT_EQ(point.colour.y, 0.25);
  Light ambient = std::get<Light>(parse_light_setting("ambient:0.2,0.2,0.3"));
  EXPECT_EQ(ambient.kind, LightKind::ambient);
  EXPECT_EQ(ambient.colour.z, 0.3);
  EXPECT_EQ(std::get<Light>(parse_light_setting("ambient")).colour.x, 0.1);
  EXPECT_NE(error_of(parse_light_setting("spot:0,0,1")).find("unknown light"), std::string::npos);
  EXPECT_NE(error_of(parse_light_setting("distant:0,0")).find("expected 3"), std::string::npos);
  EXPECT_NE(error_of(parse_light_setting("distant:0,0,0")).find("must not be 0,0,0"), std::string::npos);
  EXPECT_NE(error_of(parse_light_setting("point:1,2,3:red")).find("light colour"), std::string::npos);
  EXPECT_NE(error_of(parse_light_setting("point:1,nan,3")).find("expected 3"), std::string::npos);
}

}  // namespace
}  // namespace mpshade::scene
