// Corpus tests loaded for the benchmarks: read a *.shader_test, optionally resize its frame, and compile
// it for one precision through the one compile pipeline (core/render/multipass_render.h).
#pragma once

#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "core/render/multipass_render.h"
#include "core/scene/scene.h"

namespace mpshade::perf {

// The repository's corpus folder (the build knows the source tree).
std::string source_corpus();

struct LoadedCase {
  scene::SceneRequest request;
};

// Reads `path`; `size` > 0 replaces the test's frame with size × size. Errors are the reader's text.
std::variant<LoadedCase, std::string> load_case(const std::string& path, int size = 0);

struct CompiledCase {
  render::CompiledRequest compiled;
  std::vector<pass::ObjectProgram> objects;  // point into `compiled`
};

// Compiles a loaded case at `precision` for `target`; errors are the compiler's messages.
std::variant<std::unique_ptr<CompiledCase>, std::string> compile_case(
    const LoadedCase& loaded, Precision precision,
    const std::string& target = std::string(select::default_target_name));

}  // namespace mpshade::perf
