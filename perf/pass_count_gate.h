// The pass-count gate: the pass count of every corpus test on every target at every precision (compiled only; no
// OpenGL), the checked-in baseline of those counts (perf/baselines/passcounts.txt: one "TEST TARGET PRECISION PASSES"
// line each, sorted, so a change diffs as the lines it changes), and the comparison that fails when a count rises.
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "perf/run_inputs.h"

namespace mpshade::perf {

struct CorpusPassCounts {
  std::vector<PassCount> counts;    // sorted by test, target, precision
  std::vector<std::string> errors;  // tests that could not be read or compiled, with the compiler's messages
};

// The configurations the gate counts: every target, and target glsl under select::perf_reference_limits
// ("glsl:instructions=20:textures=2:temporaries=4", perf/README.md "glsl partition gap"), so that the partition's
// pass counts are gated as the targets' are.
std::vector<std::string> gated_targets();

// Compiles every test of `corpus` at rgba8, fp16 and fp32 for every gated target (render::compile_request, the
// pipeline render and conform use) and counts its passes as `mpshade render` does (summed over the test's
// surface shaders).
// A corpus that cannot be listed is an error string.
std::variant<CorpusPassCounts, std::string> count_corpus_passes(const std::string& corpus);

// The baseline text: a comment header, then one line per count in sorted order.
std::string baseline_text(std::vector<PassCount> counts);
// Reads a baseline; a malformed line is reported as "FILE:LINE:COL: error: ..." in the string alternative.
std::variant<std::vector<PassCount>, std::string> parse_baseline(const std::string& path, const std::string& text);
std::variant<std::vector<PassCount>, std::string> read_baseline(const std::string& path);

struct PassCountChange {
  std::string test, target, precision;
  std::optional<int> baseline;  // absent: the test is not in the baseline
  std::optional<int> current;   // absent: the baseline's test is no longer in the corpus
};

struct GateResult {
  std::vector<PassCountChange> rises;    // fail the gate
  std::vector<PassCountChange> drops;    // pass; the baseline line should be updated
  std::vector<PassCountChange> added;    // in the corpus, not in the baseline: fail (no test escapes the gate)
  std::vector<PassCountChange> removed;  // in the baseline, not in the corpus: reported, pass
  bool passed() const { return rises.empty() && added.empty(); }
};

// Compares per (test, target, precision); both lists in any order.
GateResult compare_pass_counts(const std::vector<PassCount>& baseline, const std::vector<PassCount>& current);

// "TEST TARGET PRECISION PASSES", the baseline's line for a count.
std::string baseline_line(const std::string& test, const std::string& target, const std::string& precision, int passes);

}  // namespace mpshade::perf
