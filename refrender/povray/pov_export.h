// Writes a scene of the scene model as a POV-Ray 3.7 scene description, for what both renderers can
// express the same way: the camera (perspective or orthographic, with the same field of view and aspect),
// the six geometries with their transforms, distant (POV-Ray `parallel`) and point lights without
// shadows, and per object a pigment (constant colour, checker, image map) and an ambient/diffuse/
// specular finish. refrender/POVRAY.md gives the mapping of each part and every known difference.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/support/user_error.h"

namespace mpshade::reference::povray {

// The scene holds something POV-Ray cannot be told the same way (a light shader, a projective object
// transform, a patterned pigment on a shape whose texture coordinates POV-Ray maps differently, …). The
// message names the part and what to change.
class PovExportError : public UserError {
 public:
  using UserError::UserError;
};

// The colour of a surface before lighting. Checker and image map are laid out in the object's texture
// coordinates s, t (core/scene/README.md), which the exporter can reproduce on `quad` and `plane` only.
struct PovPigment {
  enum class Kind { constant, checker, image_map };
  Kind kind = Kind::constant;
  scene::Vec3 colour{1, 1, 1};  // constant
  // checker: cells of 1/cells_per_unit in s and t; cell (⌊s·n⌋, ⌊t·n⌋) has even_colour when the sum of
  // its indices is even (the built-in `checker` texture: n = 8, black even, white odd).
  scene::Vec3 even_colour{0, 0, 0}, odd_colour{1, 1, 1};
  int cells_per_unit = 8;
  // image_map: a bare file name (OpenEXR or PNG) that the POV-Ray runner copies next to the scene;
  // one copy of the image covers s, t ∈ [0, 1] and it repeats. Nearest texel, or bilinear (`interpolate 2`).
  std::string image_file;
  bool bilinear = false;
};

// POV-Ray's finish terms (each × the light colour; ambient and diffuse also × the pigment):
//   ambient · ambient_light, diffuse · max(0, N·L), specular · (N·H)^(1/roughness), phong · (R·L)^phong_size.
struct PovFinish {
  double ambient = 0;
  double diffuse = 0;
  double specular = 0;
  double roughness = 0.05;
  double phong = 0;
  double phong_size = 40;
};

struct PovMaterial {
  PovPigment pigment;
  PovFinish finish;
};

// The POV-Ray scene description of `scene`, with materials[i] on scene.objects[i] (the object's surface
// shaders are not read: the caller writes the ISL shader that expresses the same material). The ambient
// lights of the scene become POV-Ray's one global ambient_light (their sum); distant and point lights
// become light sources, and no object casts a shadow. `assumed_gamma 1.0`, no radiosity, black transparent background.
// Throws PovExportError when the scene cannot be expressed (see above).
std::string export_pov_scene(const scene::Scene& scene, const std::vector<PovMaterial>& materials);

}  // namespace mpshade::reference::povray
