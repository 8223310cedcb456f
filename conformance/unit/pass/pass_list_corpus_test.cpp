// The pass-list file round-trips exactly on every program the compiler makes for the corpus, for every target:
// every test file is compiled (no GL) for gl12, combiners and glsl at every precision and for a partitioned glsl,
// written, read back, written again, and the two texts must be identical. An independent argument that identity
// is the right expectation: the writer prints every field of a pass that the executor and the simulator read
// (pass_text.cpp), and the file form prints each number as the shortest decimal that strtod reads back as the
// same binary64 (std::to_chars' guarantee), so a program read back runs as the program written and prints the
// same.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "conformance/runner/corpus_index.h"
#include "core/pass/pass_list_reader.h"
#include "core/render/multipass_render.h"
#include "core/testfile/test_file.h"

namespace mpshade {
namespace {

struct RoundTripped {
  int programs = 0, passes = 0, tables = 0, shader_passes = 0, stages_passes = 0;
  std::size_t most_nodes = 0;  // in one shader pass: how far below the reader's limit (65536) the compiler stays
};

RoundTripped round_trip_corpus(const std::string& target, const std::vector<Precision>& precisions) {
  conformance::CorpusListing corpus = conformance::list_corpus("corpus");
  EXPECT_TRUE(corpus.errors.empty()) << corpus.errors.front();
  EXPECT_GT(corpus.entries.size(), 2000u);  // the corpus of docs/ARCHITECTURE.md: 2157 tests
  RoundTripped counted;
  for (const conformance::CorpusEntry& entry : corpus.entries) {
    auto read = testfile::read_test_file(entry.path);
    if (!std::holds_alternative<testfile::TestFile>(read)) {
      ADD_FAILURE() << entry.path;
      return counted;
    }
    const testfile::TestFile& test = std::get<testfile::TestFile>(read);
    for (Precision precision : precisions) {
      render::MultipassSettings settings;
      settings.target = target;
      settings.precision = precision;
      auto compiled = render::compile_request(testfile::scene_request(test), settings);
      // Tests the compiler refuses on purpose (an error expected), or that the target cannot run, have no program.
      if (std::holds_alternative<render::RenderFailure>(compiled)) continue;
      std::vector<pass::RunnableProgram> list;
      for (const render::CompiledShader& shader : std::get<render::CompiledRequest>(compiled).shaders)
        list.push_back({shader.selection.program, shader.lowered.hidden_parameter_values()});
      std::string written = pass::format_pass_list(list);
      auto again = pass::read_pass_list(written);
      if (const auto* error = std::get_if<pass::PassListError>(&again)) {
        std::size_t start = 0;
        for (int line = 1; line < error->line; ++line) start = written.find('\n', start) + 1;
        ADD_FAILURE() << entry.id << " for " << target << " at " << precision_name(precision) << ": " << error->line
                      << ":" << error->column << ": " << error->message << "\n  "
                      << written.substr(start, written.find('\n', start) - start);
        return counted;
      }
      const auto& programs_read = std::get<std::vector<pass::RunnableProgram>>(again);
      if (pass::format_pass_list(programs_read) != written) {
        ADD_FAILURE() << entry.id << " for " << target << " at " << precision_name(precision)
                      << " reads back as another text";
        return counted;
      }
      counted.programs += static_cast<int>(list.size());
      for (const pass::RunnableProgram& runnable : list) {
        counted.passes += static_cast<int>(runnable.program.passes.size());
        counted.tables += static_cast<int>(runnable.program.lookup_tables.size());
        for (const pass::Pass& p : runnable.program.passes) {
          if (const auto* shader = std::get_if<pass::ShaderPass>(&p))
            counted.most_nodes = std::max(counted.most_nodes, shader->program.nodes.size());
          counted.shader_passes += std::holds_alternative<pass::ShaderPass>(p) ? 1 : 0;
          counted.stages_passes += std::holds_alternative<pass::CombinerPass>(p) ? 1 : 0;
        }
      }
    }
  }
  std::printf("%s: round-tripped %d programs, %d passes (%d shader, at most %zu nodes; %d stages), %d lookup tables\n",
              target.c_str(), counted.programs, counted.passes, counted.shader_passes, counted.most_nodes,
              counted.stages_passes, counted.tables);
  return counted;
}

TEST(PassListCorpus, EveryGl12ProgramRoundTripsExactly) {
  RoundTripped counted = round_trip_corpus("gl12", {all_precisions.begin(), all_precisions.end()});
  EXPECT_GT(counted.programs, 6000);
  EXPECT_GT(counted.tables, 0);
}

// combiners folds gl12's passes where values stay in [0, 1] (at rgba8, and in isl at every precision).
TEST(PassListCorpus, EveryCombinersProgramRoundTripsExactly) {
  RoundTripped counted = round_trip_corpus("combiners", {all_precisions.begin(), all_precisions.end()});
  EXPECT_GT(counted.programs, 6000);
  EXPECT_GT(counted.stages_passes, 500);
}

TEST(PassListCorpus, EveryGlslProgramRoundTripsExactly) {
  RoundTripped counted = round_trip_corpus("glsl", {all_precisions.begin(), all_precisions.end()});
  EXPECT_GT(counted.programs, 6000);
  EXPECT_EQ(counted.shader_passes, counted.programs);  // unlimited: one fragment program a surface shader
  EXPECT_GT(counted.tables, 0);
}

// Partitioned (the budget docs/ARCHITECTURE.md measures), a glsl program saves into texture variables and reads them
// back: copytex passes and variable leaves.
TEST(PassListCorpus, EveryPartitionedGlslProgramRoundTripsExactly) {
  RoundTripped counted = round_trip_corpus("glsl:instructions=20:textures=2", {Precision::fp16});
  EXPECT_GT(counted.programs, 1000);
  EXPECT_GT(counted.shader_passes, counted.programs);
}

}  // namespace
}  // namespace mpshade
