// Reading a shader source (a file, or text held in memory such as a test file's section) through the
// front end with the dialect it names. The one place both the compiler pipeline and the reference
// interpreter turn a scene::ShaderSource into a typed program, so both read the same text the same way.
#pragma once

#include "core/lang/frontend.h"
#include "core/scene/scene.h"

namespace mpshade::render {

// `options.dialect`, when set, overrides the source's dialect.
lang::FrontEndResult read_shader(const scene::ShaderSource& source, lang::FrontEndOptions options);

// The kind of light a light shader of `kind` becomes (ambientlight, pointlight; distantlight otherwise).
scene::LightKind light_kind_of(lang::ast::ShaderKind kind);

// The error line for a light shader given where a surface shader belongs ("NAME: error: 'warm' is a distantlight
// shader where a surface shader belongs ..."), the same in every subcommand.
std::string light_shader_as_surface_error(const std::string& source_name, const lang::ast::FunctionDef& shader);

}  // namespace mpshade::render
