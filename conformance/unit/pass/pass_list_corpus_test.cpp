// The pass-list file round-trips exactly on every program the compiler makes for the corpus: every test
// file at every precision is compiled (no GL), written, read back, written again, and the two texts must be
// identical. An independent argument that identity is the right expectation: the writer prints every field
// of a pass (pass_text.cpp), so equal texts mean equal programs up to the writer's %.9g; and a %.9g decimal
// read by strtod and printed again with %.9g is the same decimal (the double read is within half an ulp of
// it, far inside half a unit of its ninth digit).
#include <gtest/gtest.h>

#include "conformance/runner/corpus_index.h"
#include "core/pass/pass_list_reader.h"
#include "core/render/multipass_render.h"
#include "core/testfile/test_file.h"

namespace mpshade {
namespace {

TEST(PassListCorpus, EveryCompiledProgramRoundTripsExactly) {
  conformance::CorpusListing corpus = conformance::list_corpus("corpus");
  ASSERT_TRUE(corpus.errors.empty()) << corpus.errors.front();
  ASSERT_GT(corpus.entries.size(), 2000u);  // the corpus of docs/ARCHITECTURE.md: 2157 tests
  int programs = 0, passes = 0, tables = 0;
  for (const conformance::CorpusEntry& entry : corpus.entries) {
    auto read = testfile::read_test_file(entry.path);
    ASSERT_TRUE(std::holds_alternative<testfile::TestFile>(read)) << entry.path;
    const testfile::TestFile& test = std::get<testfile::TestFile>(read);
    for (Precision precision : all_precisions) {
      render::MultipassSettings settings;
      settings.precision = precision;
      auto compiled = render::compile_request(testfile::scene_request(test), settings);
      // Tests the compiler refuses on purpose (an error expected) have no program to write.
      if (std::holds_alternative<render::RenderFailure>(compiled)) continue;
      std::vector<pass::RunnableProgram> list;
      for (const render::CompiledShader& shader : std::get<render::CompiledRequest>(compiled).shaders)
        list.push_back({shader.selection.program, shader.lowered.hidden_parameter_values()});
      std::string written = pass::format_pass_list(list);
      auto again = pass::read_pass_list(written);
      if (const auto* error = std::get_if<pass::PassListError>(&again)) {
        std::size_t start = 0;
        for (int line = 1; line < error->line; ++line) start = written.find('\n', start) + 1;
        FAIL() << entry.id << " at " << precision_name(precision) << ": " << error->line << ":" << error->column << ": "
               << error->message << "\n  " << written.substr(start, written.find('\n', start) - start);
      }
      const auto& programs_read = std::get<std::vector<pass::RunnableProgram>>(again);
      ASSERT_EQ(pass::format_pass_list(programs_read), written) << entry.id << " at " << precision_name(precision);
      programs += static_cast<int>(list.size());
      for (const pass::RunnableProgram& runnable : list) {
        passes += static_cast<int>(runnable.program.passes.size());
        tables += static_cast<int>(runnable.program.lookup_tables.size());
      }
    }
  }
  std::printf("round-tripped %d programs, %d passes, %d lookup tables\n", programs, passes, tables);
  EXPECT_GT(programs, 6000);
  EXPECT_GT(tables, 0);
}

}  // namespace
}  // namespace mpshade
