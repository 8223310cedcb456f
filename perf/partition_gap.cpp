// The partition gap over the corpus (partition_gap.h).
#include "perf/partition_gap.h"

#include <map>

#include "conformance/runner/corpus_index.h"
#include "core/render/multipass_render.h"
#include "core/select/glsl_partition.h"
#include "core/select/selection.h"
#include "core/testfile/test_file.h"

namespace mpshade::perf {

std::variant<PartitionGap, std::string> measure_partition_gap(const std::string& corpus,
                                                              const select::ProgramLimits& limits,
                                                              Precision precision) {
  conformance::CorpusListing listing = conformance::list_corpus(corpus);
  if (!listing.errors.empty()) return listing.errors.front();
  if (listing.entries.empty()) return "--corpus '" + corpus + "': holds no *.shader_test file";
  PartitionGap gap;
  for (const conformance::CorpusEntry& entry : listing.entries) {
    auto read = testfile::read_test_file(entry.path);
    if (const auto* failure = std::get_if<testfile::ReadFailure>(&read)) {
      gap.errors.push_back(failure->render());
      continue;
    }
    render::MultipassSettings settings;
    settings.target = "glsl";
    settings.precision = precision;
    auto compiled = render::compile_request(testfile::scene_request(std::get<testfile::TestFile>(read)), settings);
    if (const auto* failure = std::get_if<render::RenderFailure>(&compiled)) {
      gap.errors.push_back(entry.id + ": " + failure->messages);
      continue;
    }
    const auto& request = std::get<render::CompiledRequest>(compiled);
    ++gap.tests;
    int direct_lights = 0;
    for (const scene::Light& light : request.scene.lights) direct_lights += light.kind != scene::LightKind::ambient;
    const select::ResourceContext context{direct_lights};
    for (std::size_t k = 0; k < request.shaders.size(); ++k) {
      ++gap.shaders;
      const auto& passes = request.shaders[k].selection.program.passes;
      if (passes.size() != 1 || !std::holds_alternative<pass::ShaderPass>(passes.front())) continue;
      const pass::FragmentProgram& program = std::get<pass::ShaderPass>(passes.front()).program;
      if (select::exceeded_limit(select::measure_program(program, context), limits).empty()) continue;
      ++gap.partitioned;
      int greedy = 0;
      try {
        const select::PartitionedProgram partition = select::partition_program(program, limits, context);
        greedy = static_cast<int>(partition.passes.size());
        if (partition.split_control_flow > 0) {
          ++gap.split_control_flow;
          gap.split_passes += greedy;
        }
      } catch (const select::SelectionError& error) {
        ++gap.unpartitionable;
        gap.refused.push_back(entry.id + ":" + std::to_string(error.origin().line) + ": " + error.what());
        continue;
      }
      const std::optional<int> optimal = select::optimal_pass_count(program, limits, context);
      if (!optimal) continue;
      ++gap.searched;
      gap.gaps.push_back({entry.id, static_cast<int>(k), greedy, *optimal});
    }
  }
  return gap;
}

std::string format_partition_gap(const PartitionGap& gap, const select::ProgramLimits& limits) {
  int greedy = 0, optimal = 0, worse = 0, largest = 0;
  std::map<int, int> by_gap;
  for (const ShaderGap& g : gap.gaps) {
    greedy += g.greedy;
    optimal += g.optimal;
    worse += g.greedy > g.optimal;
    largest = std::max(largest, g.greedy - g.optimal);
    ++by_gap[g.greedy - g.optimal];
  }
  std::string text = "limits " + select::program_limits_text(limits) + ": " + std::to_string(gap.tests) + " tests, " +
                     std::to_string(gap.shaders) + " surface shaders, " + std::to_string(gap.partitioned) +
                     " over a limit (" + std::to_string(gap.unpartitionable) + " refused; " +
                     std::to_string(gap.split_control_flow) + " with varying control flow split under stencil bits, " +
                     std::to_string(gap.split_passes) + " passes in all), " + std::to_string(gap.searched) +
                     " small enough for the exhaustive search (at most " +
                     std::to_string(select::exhaustive_max_cut_candidates) + " cut candidates)\n\n";
  text += "| searched shaders | greedy passes | optimal passes | greedy above optimal | largest gap |\n";
  text += "| --- | --- | --- | --- | --- |\n";
  text += "| " + std::to_string(gap.searched) + " | " + std::to_string(greedy) + " | " + std::to_string(optimal) +
          " | " + std::to_string(worse) + " | " + std::to_string(largest) + " |\n\n";
  text += "| greedy − optimal | shaders |\n| --- | --- |\n";
  for (const auto& [difference, count] : by_gap)
    text += "| " + std::to_string(difference) + " | " + std::to_string(count) + " |\n";
  for (const ShaderGap& g : gap.gaps)
    if (g.greedy != g.optimal)
      text += "\n" + g.test + " shader " + std::to_string(g.shader) + ": greedy " + std::to_string(g.greedy) +
              ", optimal " + std::to_string(g.optimal);
  for (const std::string& refused : gap.refused) text += "\nrefused: " + refused;
  return text + "\n";
}

}  // namespace mpshade::perf
