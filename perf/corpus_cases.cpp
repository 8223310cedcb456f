// Loading and compiling corpus tests for the benchmarks (see corpus_cases.h).
#include "perf/corpus_cases.h"

#include "core/testfile/test_file.h"

namespace mpshade::perf {

std::string source_corpus() { return std::string(MPSHADE_SOURCE_DIR) + "/corpus"; }

std::variant<LoadedCase, std::string> load_case(const std::string& path, int size) {
  auto read = testfile::read_test_file(path);
  if (const auto* failure = std::get_if<testfile::ReadFailure>(&read)) return failure->render();
  LoadedCase loaded{testfile::scene_request(std::get<testfile::TestFile>(read))};
  if (size > 0) loaded.request.scene.width = loaded.request.scene.height = size;
  return loaded;
}

std::variant<std::unique_ptr<CompiledCase>, std::string> compile_case(const LoadedCase& loaded, Precision precision,
                                                                      const std::string& target) {
  render::MultipassSettings settings;
  settings.target = target;
  settings.precision = precision;
  auto compiled = render::compile_request(loaded.request, settings);
  if (const auto* failure = std::get_if<render::RenderFailure>(&compiled)) return failure->messages;
  auto result = std::make_unique<CompiledCase>();
  result->compiled = std::move(std::get<render::CompiledRequest>(compiled));
  result->objects = render::object_programs(result->compiled);
  return result;
}

}  // namespace mpshade::perf
