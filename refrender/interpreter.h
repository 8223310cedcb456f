// The fp64 reference interpreter: evaluates the typed syntax tree of the front end (core/lang) per
// pixel, in double precision, from a G-buffer (GL-rasterised, core/gl/gbuffer.h, or ray-cast,
// ray_caster.h). It shares the front end with the compiler and nothing else: uniform and parameter
// expressions are evaluated here too (never taken from lang::FoldResult), so a folding bug of the
// compiler cannot hide in the reference. The semantics are written out in refrender/README.md
// ("Interpreter"); every choice the specification leaves open is listed there.
//
//   std::vector<lang::FrontEndResult> shaders = ...;            // checked without errors
//   reference::ObjectShaders surfaces{{&*shaders[0].program}};  // one list per scene object
//   auto g = reference::ray_cast_samples(scene);                // or gl::rasterize_gbuffer(scene, needed)
//   reference::Rendering out = reference::interpret(scene, surfaces, g, textures::texture_resolver(dir));
#pragma once

#include <array>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/gl/gbuffer.h"
#include "core/image/image.h"
#include "core/lang/checker.h"
#include "core/scene/scene.h"
#include "core/scene/texture.h"
#include "core/support/user_error.h"
#include "refrender/surface_samples.h"

namespace mpshade::reference {

// A problem with the inputs of a rendering (an unknown or malformed --param, an unknown texture, a
// light shader used as a surface, an evaluation that does not terminate): a user error, reported with
// the message (which names the parameter, texture or shader) and exit status 1.
class InterpreterError : public UserError {
 public:
  using UserError::UserError;
};

// The surface shaders of each scene object (index = scene object), applied in turn.
using ObjectShaders = std::vector<std::vector<const lang::TypedProgram*>>;
// The light shader of each scene light (index = scene light; nullptr or missing: none, the light's own
// colour and placement apply).
using LightShaders = std::vector<const lang::TypedProgram*>;

struct Rendering {
  int width = 0;
  int height = 0;
  // RGBA per pixel in fp64, row-major, BOTTOM row first (the G-buffer's order). Uncovered pixels hold
  // the background (0, 0, 0, 0).
  std::vector<std::array<double, 4>> pixels;
  long long nan_pixels = 0;        // pixels with at least one NaN channel
  long long infinite_pixels = 0;   // pixels with an infinite channel and no NaN
  long long while_bound_hits = 0;  // pixel-loops of isl+ `while` stopped by the iteration bound
  long long node_evaluations = 0;  // syntax-tree nodes evaluated over every pixel (statements included)

  const std::array<double, 4>& at(int x, int y) const {
    return pixels[static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)];
  }
  // The image (top row first, binary32, as core/image expects), values unchanged but rounded to binary32.
  image::Image to_image() const;
};

// The iteration bound of an isl+ `while` at one pixel (the compiler's varying loops stop at the same count).
inline constexpr int while_iteration_bound = 1000;
// Statements and expressions evaluated at one pixel before the evaluation is declared non-terminating.
inline constexpr long long pixel_step_budget = 50'000'000;

// Called after every assignment and call statement a surface shader executes (not its light shaders), with
// the pixel (y counts from the bottom row, as in Rendering), the statement's first line and FB after it. `mpshade
// triage` finds the first statement where the compiler's passes go wrong by it.
using StatementObserver = std::function<void(int x, int y, int line, const std::array<double, 4>& framebuffer)>;

// Shades every covered pixel with the surface shaders of the object seen there, after running the light
// shaders of the scene's lights at that pixel. Shader parameters come from scene.parameters (NAME=VALUE, typed against
// each shader's declaration; a name no shader declares is an error), textures through `resolve_texture`. Throws
// InterpreterError for user errors; the samples must hold the attributes required_attributes() names.
Rendering interpret(const scene::Scene& scene, const ObjectShaders& shaders, const SurfaceSamples& samples,
                    const scene::TextureResolver& resolve_texture, const LightShaders& light_shaders = {},
                    const StatementObserver& after_statement = {});
// The same from a G-buffer (its binary32 values widened to fp64).
Rendering interpret(const scene::Scene& scene, const ObjectShaders& shaders, const gl::GBuffer& gbuffer,
                    const scene::TextureResolver& resolve_texture, const LightShaders& light_shaders = {});

// The G-buffer attributes the shaders read (texture coordinates for texture(), position for project(),
// position and normal for environment() and the directional lighting built-ins), following calls into
// user functions; only these need to be rasterised.
gl::AttributeSet required_attributes(const lang::TypedProgram& program);

// Whether a file defines a light shader (ambientlight, distantlight, pointlight) rather than a surface.
bool is_light_shader_program(const lang::TypedProgram& program);

}  // namespace mpshade::reference
