// mpshade_corpus_lint: renders the fp64 reference of every test of a corpus (on the GL G-buffer, as the
// conformance runner does) and applies the corpus lint (corpus_lint.h) to it. Prints each finding as
// "PATH: error|notice: [rule] message", then the counts the corpus is judged by (tests that fill no pixel,
// trivial references with their share); exits 0 when there is no error, 1 when there is, 2 on a usage error.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <regex>

#include "conformance/lint/corpus_lint.h"
#include "conformance/runner/case_runner.h"
#include "conformance/runner/corpus_index.h"
#include "core/gl/offscreen_context.h"
#include "core/support/internal_error.h"
#include "refrender/reference_render.h"

namespace {

using namespace mpshade;

// The lint judges a null result by oracle (c) alone (corpus_lint.h); the runner's verdict also holds every case,
// declared divergences included, to oracle (b): the GL image against the pass simulator emulating the precision,
// within the executor's argued bound (case_evaluation.h). Where (c) cannot tell an executor that draws nothing
// from a correct one (null-passes), or a divergence bounds no value (divergence-no-bound), the case is run with an
// executor that draws nothing: when the runner fails it, (b) is the numeric bound with force, and the finding is
// settled. Returns how many findings it removed.
int settle_by_emulation(conformance::CaseRunner& blank_executor, const testfile::TestFile& test,
                        const std::string& test_id, std::vector<conformance::lint::Finding>& findings) {
  std::map<Precision, bool> fails_blank;  // by precision, run once
  int settled = 0;
  for (auto it = findings.begin(); it != findings.end();) {
    const bool settleable = it->precision && (it->rule == "null-passes" || it->rule == "divergence-no-bound");
    if (!settleable) {
      ++it;
      continue;
    }
    auto known = fails_blank.find(*it->precision);
    if (known == fails_blank.end()) {
      conformance::CaseResult result = blank_executor.run(test, test_id, *it->precision);
      const bool by_b = result.status == conformance::CaseStatus::fail && result.evaluation &&
                        std::find(result.evaluation->disagreeing.begin(), result.evaluation->disagreeing.end(),
                                  conformance::Oracle::executor) != result.evaluation->disagreeing.end();
      known = fails_blank.emplace(*it->precision, by_b).first;
    }
    if (known->second) {
      it = findings.erase(it);
      ++settled;
    } else {
      ++it;
    }
  }
  return settled;
}

int lint_corpus(const std::string& root, const std::string& filter, bool strict) {
  conformance::CorpusListing listing = conformance::list_corpus(root);
  for (const std::string& error : listing.errors) std::cerr << error << "\n";
  if (!listing.errors.empty()) return 1;
  std::regex selection;
  try {
    selection = std::regex(filter.empty() ? std::string(".*") : filter, std::regex::ECMAScript);
  } catch (const std::regex_error& error) {
    std::cerr << "mpshade_corpus_lint: error: --filter '" << filter << "' is not a regular expression (" << error.what()
              << ")\nhint: an ECMAScript regex over test ids, e.g. '^generated/'\n";
    return 2;
  }

  // The runner owns the process's OSMesa context (current from here on: the references render on it too). It
  // runs the executor with no passes, an executor that draws nothing, for the findings oracle (b) can settle.
  conformance::CaseRunner blank_executor;
  conformance::FaultInjection draws_nothing;
  draws_nothing.executor_only = [](pass::PassProgram& program) { program.passes.clear(); };
  blank_executor.inject_faults(draws_nothing);
  metrics::FlipEvaluator flip;
  conformance::lint::Options options;
  options.strict = strict;
  int tests = 0, errors = 0, notices = 0, unrendered = 0, fill_nothing = 0, trivial = 0, settled_by_b = 0;
  std::map<std::string, int> by_rule;
  auto start = std::chrono::steady_clock::now();
  for (const conformance::CorpusEntry& entry : listing.entries) {
    if (!std::regex_search(entry.id, selection)) continue;
    ++tests;
    auto read = testfile::read_test_file(entry.path);
    if (const auto* failure = std::get_if<testfile::ReadFailure>(&read)) {
      std::cerr << failure->render();
      ++errors, ++unrendered;
      continue;
    }
    const testfile::TestFile& test = std::get<testfile::TestFile>(read);
    auto rendered =
        reference::render_reference(testfile::scene_request(test), {}, conformance::builtin_textures_only());
    if (const auto* failure = std::get_if<reference::ReferenceFailure>(&rendered)) {
      std::cout << entry.path << ": error: [unrendered] the reference cannot render the test:\n" << failure->messages;
      ++errors, ++unrendered;
      continue;
    }
    image::Image reference = std::get<reference::ReferenceRendering>(rendered).rendering.to_image();
    conformance::lint::ReferenceShape shape = conformance::lint::describe_reference(reference);
    if (shape.covered == 0) ++fill_nothing;
    if (shape.trivial) ++trivial;
    std::vector<conformance::lint::Finding> findings =
        conformance::lint::lint_test(test, entry.id, reference, options, flip);
    settled_by_b += settle_by_emulation(blank_executor, test, entry.id, findings);
    conformance::lint::accept_smoke(test, entry.id, findings);
    for (const conformance::lint::Finding& finding : findings) {
      std::cout << entry.path << ": " << (finding.is_error ? "error" : "notice") << ": [" << finding.rule << "] "
                << finding.message << "\n";
      (finding.is_error ? errors : notices) += 1;
      ++by_rule[finding.rule];
    }
  }
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (tests == 0) {
    std::cerr << "mpshade_corpus_lint: error: no test of " << root << " matches --filter '" << filter << "'\n";
    return 1;
  }
  std::printf("%d tests linted in %.1f s: %d errors, %d notices\n", tests, seconds, errors, notices);
  for (const auto& [rule, count] : by_rule) std::printf("  %-28s %d\n", rule.c_str(), count);
  std::printf("references that fill no pixel: %d\n", fill_nothing);
  std::printf("trivial references (one colour, or one colour on the background): %d of %d (%.1f%%)\n", trivial, tests,
              100.0 * trivial / tests);
  std::printf("findings settled by oracle (b), the emulating simulator (an executor that draws nothing fails): %d\n",
              settled_by_b);
  std::printf("smoke expectations, accepted for their stated reason (an image that draws nothing meets them): %d\n",
              by_rule.count("smoke") ? by_rule.at("smoke") : 0);
  if (unrendered > 0) std::printf("tests whose reference did not render: %d\n", unrendered);
  return errors > 0 ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The corpus lint: can every test of the corpus fail? (corpus/README.md, \"The corpus lint\")",
               "mpshade_corpus_lint"};
  std::string root = "corpus", filter;
  bool strict = false;
  app.add_option("corpus", root, "the corpus folder")->capture_default_str();
  app.add_option("--filter", filter, "an ECMAScript regex over test ids (language/0001_...): lint those only");
  app.add_flag("--strict", strict, "a divergence that does not diverge in the final values is an error");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& help) {
    return app.exit(help);
  } catch (const CLI::ParseError& error) {
    std::cerr << "mpshade_corpus_lint: error: " << error.what()
              << "\nhint: mpshade_corpus_lint [CORPUS] [--filter REGEX] [--strict]; see --help\n";
    return 2;
  }
  try {
    return lint_corpus(root, filter, strict);
  } catch (const InternalError& error) {
    std::cerr << error.what() << "\n";
    return 3;
  } catch (const std::exception& error) {
    std::cerr << "mpshade_corpus_lint: error: " << error.what() << "\n";
    return 1;
  }
}
