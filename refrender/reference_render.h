// A scene rendered by the fp64 reference: light shaders read and placed, surface shaders read, the
// surface samples taken (a widened binary32 G-buffer from OpenGL of only the attributes the shaders read,
// or the analytic ray caster), then the interpreter (interpreter.h). `mpshade ref`, `mpshade conform` and
// the conformance runner render the reference through this one function.
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "core/scene/scene.h"
#include "core/scene/texture.h"
#include "refrender/interpreter.h"

namespace mpshade::reference {

struct ReferenceSettings {
  bool ray_cast = false;  // analytic surface samples instead of the GL G-buffer
  std::string dialect;    // "", "isl" or "isl+": overrides each source's own when not empty
  std::vector<std::string> include_directories;
  StatementObserver after_statement;  // FB after every surface-shader statement (interpreter.h), for triage
};

struct ReferenceRendering {
  Rendering rendering;
  std::string messages;  // warnings from the front end, if any
};

struct ReferenceFailure {
  std::string messages;  // complete "file:line:col: error: ..." lines (or "NAME: error: ..."), ready to print
};

// Renders `request` (its scene's first object). Without ray_cast requires a current gl::OffscreenContext.
std::variant<ReferenceRendering, ReferenceFailure> render_reference(const scene::SceneRequest& request,
                                                                    const ReferenceSettings& settings,
                                                                    const scene::TextureResolver& resolve_texture);

}  // namespace mpshade::reference
