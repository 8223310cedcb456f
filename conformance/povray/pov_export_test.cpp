// The POV-Ray exporter: the structural choices of the text it writes (lights, shadows, ambient, camera)
// and every scene it refuses. Whether the numbers it writes make POV-Ray render what the reference
// renders is what povray_crosscheck_test.cpp checks.
#include "refrender/povray/pov_export.h"

#include <gtest/gtest.h>

#include <string>

namespace mpshade::reference::povray {
namespace {

using scene::GeometryKind;

scene::Scene one_object_scene(GeometryKind geometry) {
  scene::Scene s;
  s.camera = scene::default_camera_for(geometry);
  scene::SceneObject object;
  object.geometry = geometry;
  s.objects.push_back(object);
  return s;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(PovExport, LightsCastNoShadowsButKeepHighlights) {
  scene::Scene s = one_object_scene(GeometryKind::sphere);
  s.lights = {scene::distant_light_toward({0, 0, 2}), scene::point_light_at({1, 2, 3}, {0.5, 0.25, 1})};
  std::string text = export_pov_scene(s, {PovMaterial{}});
  // shadowless lights would also lose their highlights (POVRAY.md): the objects carry no_shadow instead.
  EXPECT_FALSE(contains(text, "shadowless")) << text;
  EXPECT_TRUE(contains(text, "no_shadow")) << text;
  // The distant light: normalised direction, far away, parallel toward the origin.
  EXPECT_TRUE(contains(text, "light_source { <0, 0, 1000> color rgb <1, 1, 1> parallel point_at <0, 0, 0> }")) << text;
  EXPECT_TRUE(contains(text, "light_source { <1, 2, 3> color rgb <0.5, 0.25, 1> }")) << text;
  EXPECT_TRUE(contains(text, "assumed_gamma 1.0")) << text;
}

TEST(PovExport, AmbientLightsBecomeTheirSumTimesIntensity) {
  scene::Scene s = one_object_scene(GeometryKind::sphere);
  scene::Light a;
  a.kind = scene::LightKind::ambient;
  a.colour = {0.25, 0.5, 1};
  scene::Light b = a;
  b.intensity = 0.5;  // adds (0.125, 0.25, 0.5)
  s.lights = {a, b};
  std::string text = export_pov_scene(s, {PovMaterial{}});
  EXPECT_TRUE(contains(text, "ambient_light color rgb <0.375, 0.75, 1.5>")) << text;
  EXPECT_FALSE(contains(text, "light_source")) << text;
}

TEST(PovExport, DefaultPerspectiveCameraHasTheVerticalFieldOfViewAndTheAspect) {
  scene::Scene s = one_object_scene(GeometryKind::sphere);
  s.width = 64;
  s.height = 32;
  std::string text = export_pov_scene(s, {PovMaterial{}});
  // 45° vertical: up spans 2·tan(22.5°) = 2(√2 − 1) = 0.828427…; right is twice that (aspect 2), along +x.
  EXPECT_TRUE(contains(text, "location <0, 0, 4>")) << text;
  EXPECT_TRUE(contains(text, "direction <0, 0, -1>")) << text;
  EXPECT_TRUE(contains(text, "right <1.65685424949238")) << text;
  EXPECT_TRUE(contains(text, "up <0, 0.82842712474619")) << text;
}

TEST(PovExport, FinishWritesBlinnAsSpecularAndRoughnessAndPhongAsItself) {
  PovMaterial material;
  material.finish = {0.1, 0.6, 0.3, 0.05, 0.2, 12};
  std::string text = export_pov_scene(one_object_scene(GeometryKind::sphere), {material});
  EXPECT_TRUE(contains(text, "ambient 0.10000000000000001 diffuse 0.59999999999999998 brilliance 1")) << text;
  EXPECT_TRUE(contains(text, "specular 0.29999999999999999 roughness 0.050000000000000003")) << text;
  EXPECT_TRUE(contains(text, "phong 0.20000000000000001 phong_size 12")) << text;
}

void expect_refused(const scene::Scene& s, const std::vector<PovMaterial>& materials, const std::string& why) {
  try {
    std::string text = export_pov_scene(s, materials);
    ADD_FAILURE() << "expected a PovExportError mentioning '" << why << "', got:\n" << text;
  } catch (const PovExportError& error) {
    EXPECT_TRUE(contains(error.what(), why)) << error.what();
  }
}

TEST(PovExport, RefusesWhatPovRayCannotBeToldTheSameWay) {
  scene::Scene s = one_object_scene(GeometryKind::sphere);
  expect_refused(s, {}, "1 objects but 0 materials");

  scene::Scene shaded_light = s;
  shaded_light.lights = {scene::distant_light_toward({0, 0, 1})};
  shaded_light.lights[0].shader = scene::ShaderSource{"sun.isl", std::nullopt, ""};
  expect_refused(shaded_light, {PovMaterial{}}, "light shader (sun.isl)");

  scene::Scene projective = s;
  projective.objects[0].object_to_world[0][3] = 0.5;
  expect_refused(projective, {PovMaterial{}}, "not affine");

  PovMaterial checker;
  checker.pigment.kind = PovPigment::Kind::checker;
  expect_refused(s, {checker}, "only on quad and plane");

  PovMaterial image_with_folder;
  image_with_folder.pigment.kind = PovPigment::Kind::image_map;
  image_with_folder.pigment.image_file = "textures/bricks.exr";
  expect_refused(one_object_scene(GeometryKind::quad), {image_with_folder}, "bare file name");

  PovMaterial image_tiff = image_with_folder;
  image_tiff.pigment.image_file = "bricks.tif";
  expect_refused(one_object_scene(GeometryKind::quad), {image_tiff}, "neither .exr nor .png");
}

}  // namespace
}  // namespace mpshade::reference::povray
