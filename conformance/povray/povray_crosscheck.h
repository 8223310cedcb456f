// Renders one scene with POV-Ray and with the fp64 reference (ray-cast samples + interpreter running ISL
// shaders of the same materials), and compares the two: mean LDR-FLIP over the image and max abs over the
// flat regions (refrender/POVRAY.md, "Comparison").
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/image/image.h"
#include "core/scene/scene.h"
#include "refrender/povray/pov_export.h"

namespace mpshade::povray_crosscheck {

// One object's material, told to each renderer in its own terms: an ISL surface shader
// (isl_surface_source) and a POV-Ray pigment and finish (pov_material).
struct SurfaceMaterial {
  enum class Base { constant, checker, image_map };
  // constant: `colour`. checker: the built-in `checker` texture, nearest texel, against POV-Ray's checker
  // pigment. image_map: the built-in texture `image_builtin` written as an EXR file that both read.
  Base base = Base::constant;
  scene::Vec3 colour{1, 1, 1};
  std::string image_builtin;
  bool bilinear = false;  // image_map: bilinear (POV-Ray interpolate 2) rather than nearest texel
  double ambient = 0, diffuse = 0, specular = 0;
  double exponent = 1;  // ISL specular(exponent); POV-Ray roughness = 1/exponent
  // POV-Ray's phong (R·L)^phong_size instead of specular/roughness; ISL keeps specular(exponent), which
  // has no Phong counterpart (the documented difference: exponent ≈ 4·phong_size).
  bool phong = false;
  double phong_size = 0;
};

// The ISL surface shader (dialect isl) of the material: (ka·ambient() + kd·diffuse())·base + ks·specular(e).
std::string isl_surface_source(const SurfaceMaterial& material, const std::string& shader_name);
// The POV-Ray pigment and finish of the material.
reference::povray::PovMaterial pov_material(const SurfaceMaterial& material);
// The file name both renderers read for an image-map material ("" for the others).
std::string image_map_file_name(const SurfaceMaterial& material);

struct CrossCheckCase {
  std::string name;
  scene::Scene scene;                      // camera, objects, lights, size
  std::vector<SurfaceMaterial> materials;  // one per object
  double flip_bound = 0.05;                // mean LDR-FLIP must not exceed it
  double flat_abs_bound = 0.01;            // max |ref − pov| over the flat regions must not exceed it
  std::string note;                        // which models coincide, or the documented difference
};

struct Comparison {
  double mean_flip = 0;
  double flat_max_abs = 0;
  int flat_max_x = 0, flat_max_y = 0;  // where (top row first)
  long flat_pixels = 0;
  long coverage_differences = 0;  // pixels covered by an object in exactly one of the two images
  double povray_seconds = 0;
  bool passes(const CrossCheckCase& bounds) const {
    return flat_pixels > 0 && mean_flip <= bounds.flip_bound && flat_max_abs <= bounds.flat_abs_bound;
  }
};

struct CrossCheckRun {
  image::Image reference;  // linear RGBA, top row first; alpha 0 where nothing was hit
  image::Image povray;
  // The flat pixels (top row first): each pixel off the image border whose 3×3 neighbourhood is covered,
  // in the reference's ray-cast samples, by the object seen at the pixel, and covered (alpha 1) in POV-Ray's
  // image. Silhouettes and the borders between objects are excluded; texture edges are not.
  std::vector<bool> flat;
  std::string pov_scene_text;
  std::vector<std::string> isl_sources;
  Comparison comparison;
};

// Renders `reference_case` with the reference and `povray_case.scene` with POV-Ray (the same case
// unless a test deliberately changes POV-Ray's side), writing texture files into `work_folder`, and
// compares them. Throws on any rendering error (a shader that does not check, POV-Ray failing).
CrossCheckRun run_cross_check(const CrossCheckCase& reference_case, const scene::Scene& povray_scene,
                              const std::filesystem::path& work_folder);

// Writes reference.exr/.png, povray.exr/.png, flip.png, scene.pov and the shaders into `folder`.
void write_artefacts(const CrossCheckRun& run, const std::filesystem::path& folder);

// "mean FLIP 0.0012 (bound 0.005), flat max abs 3.1e-04 at (40, 12) over 9000 pixels (bound 0.002), ..."
std::string describe(const Comparison& comparison, const CrossCheckCase& bounds);

}  // namespace mpshade::povray_crosscheck
