// The fp64 reference (analytic ray caster + interpreter running ISL shaders) against POV-Ray 3.7 on scenes
// both can express: one TEST_P case per scene, each bounded by mean LDR-FLIP and by max abs over the flat
// regions; negative tests that a wrong light direction fails the same check; and the known differences of
// refrender/POVRAY.md as tests that each is there, at its measured size. Every bound below was set from a
// measured value (POVRAY.md lists them all); `note` says where the models differ.
#include "conformance/povray/povray_crosscheck.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "refrender/povray/temporary_folder.h"

namespace mpshade::povray_crosscheck {
namespace {

namespace fs = std::filesystem;
using scene::GeometryKind;
using scene::Matrix4;
using scene::Vec3;
using Base = SurfaceMaterial::Base;

scene::SceneObject shape(GeometryKind geometry, const Matrix4& object_to_world = Matrix4::identity()) {
  scene::SceneObject object;
  object.geometry = geometry;
  object.object_to_world = object_to_world;
  return object;
}

scene::Light ambient(Vec3 colour) {
  scene::Light light;
  light.kind = scene::LightKind::ambient;
  light.colour = colour;
  return light;
}

// Intensity scales the colour on both sides (POV-Ray is given colour · intensity).
scene::Light with_intensity(scene::Light light, double intensity) {
  light.intensity = intensity;
  return light;
}

scene::Camera perspective(Vec3 eye, Vec3 target, double field_of_view_degrees) {
  scene::Camera camera;
  camera.projection = scene::Projection::perspective;
  camera.eye = eye;
  camera.target = target;
  camera.field_of_view_degrees = field_of_view_degrees;
  return camera;
}

scene::Camera orthographic(Vec3 eye, Vec3 target, double half_width, double half_height) {
  scene::Camera camera;
  camera.projection = scene::Projection::orthographic;
  camera.eye = eye;
  camera.target = target;
  camera.left = -half_width, camera.right = half_width;
  camera.bottom = -half_height, camera.top = half_height;
  return camera;
}

scene::Scene make_scene(int width, int height, const scene::Camera& camera, std::vector<scene::SceneObject> objects,
                        std::vector<scene::Light> lights) {
  scene::Scene s;
  s.width = width;
  s.height = height;
  s.camera = camera;
  s.objects = std::move(objects);
  s.lights = std::move(lights);
  return s;
}

// The default camera of every geometry but the quad: 45° from (0, 0, 4) toward the origin.
const scene::Camera default_perspective = scene::default_camera_for(GeometryKind::sphere);
const scene::Camera default_quad_camera = scene::default_camera_for(GeometryKind::quad);

SurfaceMaterial matte(Vec3 colour, double ambient_weight, double diffuse_weight) {
  SurfaceMaterial m;
  m.colour = colour;
  m.ambient = ambient_weight;
  m.diffuse = diffuse_weight;
  return m;
}

SurfaceMaterial blinn(Vec3 colour, double ambient_weight, double diffuse_weight, double specular_weight,
                      double exponent) {
  SurfaceMaterial m = matte(colour, ambient_weight, diffuse_weight);
  m.specular = specular_weight;
  m.exponent = exponent;
  return m;
}

// POV-Ray phong/phong_size against ISL specular(4·phong_size): the Blinn exponent that matches Phong's
// highlight width near its peak ((N·H)^4n ≈ (R·L)^n for small angles).
SurfaceMaterial phong(Vec3 colour, double diffuse_weight, double phong_weight, double phong_size) {
  SurfaceMaterial m = blinn(colour, 0, diffuse_weight, phong_weight, 4 * phong_size);
  m.phong = true;
  m.phong_size = phong_size;
  return m;
}

SurfaceMaterial textured(Base base, const std::string& builtin, bool bilinear, double ambient_weight,
                         double diffuse_weight) {
  SurfaceMaterial m = matte({1, 1, 1}, ambient_weight, diffuse_weight);
  m.base = base;
  m.image_builtin = builtin;
  m.bilinear = bilinear;
  return m;
}

// The bounds of a case and why they are what they are. Every number is a measured worst case times about two
// (refrender/POVRAY.md has each scene's values).
struct Bounds {
  double flip;
  double flat_abs;
  const char* note;
};
// The models coincide: what is left is POV-Ray's half-float EXR output, which rounds a value below 1 by at
// most 2⁻¹² ≈ 2.44e-4 (the measured maximum over these scenes) and gives a mean FLIP of at most 0.0025.
const Bounds same_model{0.005, 5e-4, "same model"};
// POV-Ray's Phong highlight against ISL's Blinn specular(4·phong_size) on a sphere: measured mean FLIP 0.0065
// and max abs 0.039 (refrender/POVRAY.md, "Phong").
const Bounds phong_against_blinn{0.02, 0.08, "POV-Ray phong against ISL specular(4 phong_size)"};

CrossCheckCase make_case(std::string name, scene::Scene s, std::vector<SurfaceMaterial> materials,
                         const Bounds& bounds) {
  return {std::move(name), std::move(s), std::move(materials), bounds.flip, bounds.flat_abs, bounds.note};
}

std::vector<CrossCheckCase> cross_check_cases() {
  const Vec3 white{1, 1, 1};
  std::vector<CrossCheckCase> cases;
  // Flat shading on the quad: constant over the image, so max abs is POV-Ray's half-float output rounding.
  cases.push_back(
      make_case("quad_ambient_only",
                make_scene(64, 64, default_quad_camera, {shape(GeometryKind::quad)}, {ambient({0.5, 0.6, 0.7})}),
                {matte({0.8, 0.4, 0.2}, 1, 0)}, same_model));
  cases.push_back(make_case("quad_diffuse_distant_light",
                            make_scene(64, 64, default_quad_camera, {shape(GeometryKind::quad)},
                                       {scene::distant_light_toward({1, 2, 3}, {0.9, 0.9, 0.9})}),
                            {matte({0.3, 0.6, 0.9}, 0, 1)}, same_model));
  cases.push_back(make_case(
      "quad_diffuse_point_light",
      make_scene(96, 96, default_quad_camera, {shape(GeometryKind::quad)}, {scene::point_light_at({0.3, -0.2, 0.8})}),
      {matte({0.9, 0.8, 0.7}, 0, 1)}, same_model));
  cases.push_back(make_case("quad_blinn_point_light_orthographic",
                            make_scene(96, 96, default_quad_camera, {shape(GeometryKind::quad)},
                                       {scene::point_light_at({0.2, 0.3, 1.5}, {0.9, 0.9, 0.9})}),
                            {blinn({0.2, 0.4, 0.8}, 0, 0.5, 0.5, 20)}, same_model));
  cases.push_back(make_case(
      "sphere_diffuse_distant_light",
      make_scene(96, 96, default_perspective, {shape(GeometryKind::sphere)}, {scene::distant_light_toward({1, 1, 1})}),
      {matte(white, 0, 1)}, same_model));
  cases.push_back(
      make_case("sphere_ambient_and_two_coloured_lights",
                make_scene(96, 96, default_perspective, {shape(GeometryKind::sphere)},
                           {ambient({0.2, 0.2, 0.2}), scene::distant_light_toward({-1, 0.5, 1}, {0.8, 0.2, 0.1}),
                            with_intensity(scene::distant_light_toward({1, 0.3, 0.8}, {0.2, 0.6, 1.4}), 0.5)}),
                {matte({0.9, 0.9, 0.9}, 0.3, 1)}, same_model));
  cases.push_back(make_case("sphere_blinn_exponent_10_distant_light",
                            make_scene(96, 96, default_perspective, {shape(GeometryKind::sphere)},
                                       {scene::distant_light_toward({1, 1, 1}, {0.9, 0.9, 0.9})}),
                            {blinn({0.8, 0.3, 0.2}, 0, 0.6, 0.4, 10)}, same_model));
  cases.push_back(make_case(
      "sphere_blinn_exponent_60_point_light",
      make_scene(96, 96, default_perspective, {shape(GeometryKind::sphere)}, {scene::point_light_at({2, 2, 3})}),
      {blinn({0.2, 0.7, 0.3}, 0, 0.5, 0.5, 60)}, same_model));
  cases.push_back(make_case("sphere_blinn_exponent_250_sharp_highlight",
                            make_scene(96, 96, default_perspective, {shape(GeometryKind::sphere)},
                                       {ambient({0.1, 0.1, 0.1}), scene::distant_light_toward({-1, 1, 2})}),
                            {blinn({0.3, 0.3, 0.9}, 0.5, 0.35, 0.6, 250)}, same_model));
  cases.push_back(make_case("sphere_phong_size_20_against_specular_80",
                            make_scene(96, 96, default_perspective, {shape(GeometryKind::sphere)},
                                       {scene::distant_light_toward({1, 1, 1}, {0.9, 0.9, 0.9})}),
                            {phong({0.8, 0.3, 0.2}, 0.6, 0.4, 20)}, phong_against_blinn));
  cases.push_back(make_case(
      "sphere_phong_size_5_against_specular_20",
      make_scene(96, 96, default_perspective, {shape(GeometryKind::sphere)}, {scene::point_light_at({-2, 1, 3})}),
      {phong({0.3, 0.5, 0.8}, 0.5, 0.5, 5)}, phong_against_blinn));
  cases.push_back(
      make_case("torus_tilted_blinn",
                make_scene(96, 96, default_perspective, {shape(GeometryKind::torus, Matrix4::rotate(1, 0, 0, 60))},
                           {ambient({0.15, 0.15, 0.15}), scene::distant_light_toward({0.5, 1, 1}, {0.8, 0.8, 0.8})}),
                {blinn({0.9, 0.6, 0.2}, 1, 0.8, 0.2, 30)}, same_model));
  cases.push_back(make_case(
      "cube_three_faces_point_light",
      make_scene(96, 96, default_perspective,
                 {shape(GeometryKind::cube,
                        Matrix4::scale(0.8, 0.8, 0.8) * Matrix4::rotate(0, 1, 0, 30) * Matrix4::rotate(1, 0, 0, 25))},
                 {scene::point_light_at({2, 3, 4})}),
      {blinn({0.7, 0.7, 0.7}, 0, 0.8, 0.2, 40)}, same_model));
  cases.push_back(make_case(
      "cylinder_tilted_cap_and_side",
      make_scene(96, 96, default_perspective,
                 {shape(GeometryKind::cylinder, Matrix4::scale(0.7, 0.7, 0.7) * Matrix4::rotate(1, 0, 0, 35))},
                 {ambient({0.2, 0.2, 0.2}), scene::distant_light_toward({1, 1, 0.5}, {0.8, 0.8, 0.8})}),
      {blinn({0.4, 0.8, 0.5}, 1, 0.8, 0.15, 15)}, same_model));
  cases.push_back(
      make_case("plane_checker_perspective",
                make_scene(128, 96, perspective({0, 2.5, 5}, {0, 0, 0}, 45), {shape(GeometryKind::plane)},
                           {ambient({1, 1, 1}), scene::distant_light_toward({0.3, 1, 0.5}, {0.9, 0.9, 0.9})}),
                {textured(Base::checker, "", false, 0.1, 0.9)}, same_model));
  cases.push_back(make_case("quad_checker_orthographic",
                            make_scene(128, 128, default_quad_camera, {shape(GeometryKind::quad)},
                                       {ambient({1, 1, 1}), scene::distant_light_toward({0, 0, 1}, {0.7, 0.7, 0.7})}),
                            {textured(Base::checker, "", false, 0.2, 1)}, same_model));
  cases.push_back(make_case("quad_image_map_nearest",
                            make_scene(128, 128, default_quad_camera, {shape(GeometryKind::quad)}, {ambient(white)}),
                            {textured(Base::image_map, "grid", false, 1, 0)}, same_model));
  cases.push_back(make_case("quad_image_map_bilinear_magnified",
                            make_scene(100, 100, default_quad_camera, {shape(GeometryKind::quad)},
                                       {ambient({0.3, 0.3, 0.3}), scene::distant_light_toward({-1, 1, 2})}),
                            {textured(Base::image_map, "grid", true, 1, 0.7)}, same_model));
  cases.push_back(make_case("plane_image_map_bilinear_perspective",
                            make_scene(128, 96, perspective({1, 3, 4}, {0, 0, 0}, 50), {shape(GeometryKind::plane)},
                                       {ambient({0.2, 0.2, 0.2}), scene::point_light_at({0, 2, 0}, {0.8, 0.8, 0.8})}),
                            {textured(Base::image_map, "bricks", true, 1, 1)}, same_model));
  cases.push_back(make_case(
      "orthographic_wide_box_sphere_and_cube",
      make_scene(128, 64, orthographic({0, 0, 5}, {0, 0, 0}, 2, 1),
                 {shape(GeometryKind::sphere, Matrix4::scale(0.9, 0.9, 0.9) * Matrix4::translate(-1, 0, 0)),
                  shape(GeometryKind::cube,
                        Matrix4::scale(0.5, 0.5, 0.5) * Matrix4::rotate(1, 1, 0, 40) * Matrix4::translate(1.1, 0, 0))},
                 {scene::distant_light_toward({1, 1, 2}, {0.9, 0.9, 0.9})}),
      {blinn({0.9, 0.4, 0.4}, 0, 0.7, 0.3, 25), blinn({0.4, 0.4, 0.9}, 0, 0.7, 0.3, 25)}, same_model));
  cases.push_back(
      make_case("orthographic_oblique_view_of_cube",
                make_scene(80, 80, orthographic({3, 2, 4}, {0, 0, 0}, 1.8, 1.8), {shape(GeometryKind::cube)},
                           {ambient({0.2, 0.2, 0.2}), scene::distant_light_toward({1, 3, 2}, {0.8, 0.8, 0.8})}),
                {matte({0.9, 0.9, 0.9}, 1, 0.8)}, same_model));
  cases.push_back(make_case(
      "wide_perspective_three_objects",
      make_scene(128, 80, perspective({1.5, 1.2, 4.5}, {0, 0, 0}, 60),
                 {shape(GeometryKind::sphere, Matrix4::scale(0.6, 0.6, 0.6) * Matrix4::translate(-1.3, 0, 0)),
                  shape(GeometryKind::torus, Matrix4::rotate(1, 0, 0, 70)),
                  shape(GeometryKind::cylinder, Matrix4::scale(0.5, 0.8, 0.5) * Matrix4::translate(1.4, 0, -0.3))},
                 {ambient({0.1, 0.1, 0.1}), scene::point_light_at({-2, 3, 3}, {0.6, 0.6, 0.6}),
                  scene::distant_light_toward({1, 0.2, 1}, {0.35, 0.35, 0.35})}),
      {blinn({0.9, 0.2, 0.2}, 1, 0.9, 0.1, 50), blinn({0.2, 0.9, 0.2}, 1, 0.9, 0.1, 20),
       blinn({0.2, 0.2, 0.9}, 1, 0.9, 0.1, 8)},
      same_model));
  cases.push_back(make_case(
      "sphere_three_coloured_point_lights",
      make_scene(96, 96, default_perspective, {shape(GeometryKind::sphere)},
                 {scene::point_light_at({-3, 0, 3}, {0.6, 0.1, 0.1}), scene::point_light_at({3, 0, 3}, {0.1, 0.6, 0.1}),
                  scene::point_light_at({0, 3, 2}, {0.1, 0.1, 0.6})}),
      {blinn(white, 0, 0.7, 0.3, 40)}, same_model));
  // Silhouette edges at full contrast: a white torus (ambient only) on black, seen through a narrow
  // field of view so the edge is long; every difference is where the two renderers' edges differ.
  cases.push_back(make_case("torus_silhouette_edges_narrow_field_of_view",
                            make_scene(128, 128, perspective({0, 3, 9}, {0, 0, 0}, 14),
                                       {shape(GeometryKind::torus, Matrix4::rotate(0, 0, 1, 20))}, {ambient(white)}),
                            {matte(white, 1, 0)}, same_model));
  return cases;
}

// Where a failing case leaves its images for the engineer (kept; everything else is removed).
fs::path failure_folder(const std::string& name) {
  return fs::path(::testing::TempDir()) /
         ("mpshade-povray-failure-" + name + "-" + std::to_string(static_cast<long>(getpid())));
}

// The texture files of one case live in a folder of their own, removed at the end of the case.
struct WorkFolder : reference::povray::TemporaryFolder {
  explicit WorkFolder(const std::string& name) : TemporaryFolder("mpshade-povray-work-" + name) {}
};

}  // namespace

// gtest prints a failing case's parameter with this (its name, not the bytes of the struct).
void PrintTo(const CrossCheckCase& c, std::ostream* out) { *out << c.name; }

namespace {

class PovRayCrossCheck : public ::testing::TestWithParam<CrossCheckCase> {};

TEST_P(PovRayCrossCheck, MatchesTheReference) {
  const CrossCheckCase& c = GetParam();
  WorkFolder work(c.name);
  CrossCheckRun run = run_cross_check(c, c.scene, work.path());
  std::string summary = describe(run.comparison, c);
  std::printf("povray-crosscheck %s: %s [%s]\n", c.name.c_str(), summary.c_str(), c.note.c_str());
  RecordProperty("mean_flip", std::to_string(run.comparison.mean_flip));
  RecordProperty("flat_max_abs", std::to_string(run.comparison.flat_max_abs));
  if (!run.comparison.passes(c)) {
    fs::path artefacts = failure_folder(c.name);
    write_artefacts(run, artefacts);
    ADD_FAILURE() << c.name << ": " << summary << "\nboth images, the FLIP map, the .pov and the shaders are in "
                  << artefacts.string();
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, PovRayCrossCheck, ::testing::ValuesIn(cross_check_cases()),
                         [](const ::testing::TestParamInfo<CrossCheckCase>& info) { return info.param.name; });

const CrossCheckCase& case_named(const std::string& name) {
  static const std::vector<CrossCheckCase> cases = cross_check_cases();
  for (const CrossCheckCase& c : cases)
    if (c.name == name) return c;
  throw std::invalid_argument("no cross-check case named " + name);
}

// Runs POV-Ray on `povray_scene` against the reference of `c`, and prints the comparison.
Comparison compare_with(const CrossCheckCase& c, const scene::Scene& povray_scene, const std::string& label) {
  WorkFolder work(label);
  CrossCheckRun run = run_cross_check(c, povray_scene, work.path());
  std::printf("povray-crosscheck %s: %s\n", label.c_str(), describe(run.comparison, c).c_str());
  return run.comparison;
}

// The check has teeth: POV-Ray gets the light of sphere_diffuse_distant_light (toward (1, 1, 1)) from
// another direction than the reference, and the comparison with that scene's bounds must fail.
Comparison wrong_light_comparison(Vec3 povray_light_direction, const std::string& label) {
  const CrossCheckCase& c = case_named("sphere_diffuse_distant_light");
  scene::Scene wrong = c.scene;
  wrong.lights = {scene::distant_light_toward(povray_light_direction)};
  return compare_with(c, wrong, label);
}

TEST(PovRayCrossCheckNegative, MirroredLightDirectionFails) {
  const CrossCheckCase& c = case_named("sphere_diffuse_distant_light");
  Comparison wrong = wrong_light_comparison({-1, 1, 1}, "negative_mirrored_light");
  EXPECT_FALSE(wrong.passes(c)) << describe(wrong, c);
  // So wrong that even the loosest bound on mean FLIP (0.05) alone catches it.
  EXPECT_GT(wrong.mean_flip, 0.05);
}

TEST(PovRayCrossCheckNegative, LightFiveDegreesOffFails) {
  const CrossCheckCase& c = case_named("sphere_diffuse_distant_light");
  // (1, 1, 1) turned by 5° about the y axis.
  Comparison wrong = wrong_light_comparison(scene::transform_direction({1, 1, 1}, Matrix4::rotate(0, 1, 0, 5)),
                                            "negative_light_5_degrees_off");
  EXPECT_FALSE(wrong.passes(c)) << describe(wrong, c);
  // A small error: the flat-region max abs catches it where a mean alone would not.
  EXPECT_GT(wrong.flat_max_abs, c.flat_abs_bound);
}

// The documented difference at its largest: POV-Ray's Phong highlight on a plane seen obliquely is round
// where ISL's Blinn highlight is stretched toward the viewer, and no exponent makes them agree. Measured here
// (refrender/POVRAY.md, "Phong"); the test asserts the difference is visible, which also proves the
// exporter writes phong rather than specular.
TEST(PovRayKnownDifference, PhongOnAnObliquePlaneIsNotBlinn) {
  CrossCheckCase c = make_case("quad_phong_size_10_oblique_view_against_specular_40",
                               make_scene(96, 96, perspective({0, -2.2, 2.2}, {0, 0, 0}, 50),
                                          {shape(GeometryKind::quad)}, {scene::point_light_at({0, 1.5, 1})}),
                               {phong({0.9, 0.9, 0.9}, 0.4, 0.6, 10)}, same_model);
  Comparison phong_plane = compare_with(c, c.scene, c.name);
  EXPECT_GT(phong_plane.mean_flip, same_model.flip) << describe(phong_plane, c);
  EXPECT_GT(phong_plane.flat_max_abs, phong_against_blinn.flat_abs) << describe(phong_plane, c);
}

// POV-Ray turns every normal toward the viewer before shading; the reference keeps the outward normal
// (refrender/README.md: no two-sided lighting). A quad showing its back to the camera, lit from the camera's
// side: POV-Ray lights it fully, the reference gives only the ambient term. No scene above shows a back face.
TEST(PovRayKnownDifference, BackFacesAreLitByPovRayOnly) {
  CrossCheckCase c =
      make_case("quad_back_face_lit_from_the_camera_side",
                make_scene(64, 64, default_quad_camera, {shape(GeometryKind::quad, Matrix4::rotate(0, 1, 0, 180))},
                           {ambient({0.5, 0.5, 0.5}), scene::distant_light_toward({0, 0, 1})}),
                {matte({0.5, 0.5, 0.5}, 0.4, 0.8)}, same_model);
  Comparison back_face = compare_with(c, c.scene, c.name);
  // Reference (0.4·0.5)·0.5 = 0.1, POV-Ray (0.4·0.5 + 0.8·1)·0.5 = 0.5 on every pixel.
  EXPECT_NEAR(back_face.flat_max_abs, 0.4, 1e-3) << describe(back_face, c);
}

// isl clamps every FB write to [0, 1] (refrender/README.md, "Clamping"); POV-Ray does not clamp before its
// float output. An ambient light of 1.5: the reference's ambient() is stored as 1, POV-Ray keeps 1.5.
TEST(PovRayKnownDifference, OverbrightIsClampedByIslOnly) {
  CrossCheckCase c =
      make_case("quad_overbright_ambient",
                make_scene(64, 64, default_quad_camera, {shape(GeometryKind::quad)}, {ambient({1.5, 1.5, 1.5})}),
                {matte({0.5, 0.5, 0.5}, 1, 0)}, same_model);
  Comparison overbright = compare_with(c, c.scene, c.name);
  // Reference min(1.5, 1)·0.5 = 0.5, POV-Ray 1.5·0.5 = 0.75.
  EXPECT_NEAR(overbright.flat_max_abs, 0.25, 1e-3) << describe(overbright, c);
}

}  // namespace
}  // namespace mpshade::povray_crosscheck
