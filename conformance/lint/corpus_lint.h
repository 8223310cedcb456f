// The corpus lint: judges each test of the corpus as a test — can it fail? — from its file and its fp64
// reference image alone (no GL result). Pure: the caller renders the reference, so the rules are tested
// on hand-made images (conformance/unit/lint). The rules (corpus/README.md, "The corpus lint"):
//   - trivial: a reference that is one colour, or one colour on the background, must say why (`constant:`);
//     a test that says `constant:` but varies is stale;
//   - null results: no expectation may be met by the background alone (0,0,0,0: what a pass list that draws
//     nothing leaves) or by an opaque black image, judged by the runner's own verdict (case_evaluation.h);
//   - force: every value bound (max-abs, mean-abs, rmse, stored-max-abs) is below the signal it bounds — the
//     largest per-channel range of the reference (of the stored reference for stored-max-abs), or for a test
//     that says `constant:`, the reference's largest magnitude;
//   - divergences: each carries at least one numeric bound; one whose reference the precision's format holds
//     to one store (clamp, rounding, saturation change nothing) is reported as not diverging in the final
//     values (an error under `strict`: its loss, if any, is in intermediate values and should be argued);
//   - smoke: a precision that says `smoke: REASON` (a declared divergence no value bound can follow: a chaotic
//     iteration, a sawtooth table) has its null-passes and divergence-no-bound findings accepted, each reported
//     as a notice with its reason (never silently); one whose expectation has force anyway is stale (an error).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "conformance/metrics/flip.h"
#include "core/image/image.h"
#include "core/testfile/test_file.h"

namespace mpshade::conformance::lint {

struct Finding {
  std::string test_id;
  bool is_error = true;  // false: a notice (an error under strict)
  std::string rule;      // "trivial", "stale-constant", "null-passes", "bound-above-signal", "divergence-no-bound",
                         // "divergence-does-not-diverge", "smoke", "stale-smoke"
  std::string message;
  std::optional<Precision> precision = std::nullopt;  // the expectation a per-precision finding is about
};

// What the lint measures of a reference image.
struct ReferenceShape {
  int width = 0, height = 0;
  long long covered = 0;          // pixels other than the background (0,0,0,0)
  double largest_range = 0;       // max over channels of (max − min) over every pixel's finite values
  double largest_magnitude = 0;   // max |value| over finite values
  bool trivial = true;            // the covered pixels are one colour (each channel within `same_colour`)
  bool mixed_finiteness = false;  // some channel is finite at one pixel and not at another
  bool has_finite = false;        // some value is finite
};

// Two pixels are one colour when every channel differs by at most this: one rgba8 level. Variation below it
// ("nearly constant") is invisible in an rgba8 image and within the read-back of every rgba8 bound.
inline constexpr double same_colour = 1.0 / 255;

ReferenceShape describe_reference(const image::Image& reference);

struct Options {
  bool strict = false;  // a divergence that does not diverge is an error, not a notice
};

// Every finding of one test. `flip` is reused across calls.
std::vector<Finding> lint_test(const testfile::TestFile& test, const std::string& test_id,
                               const image::Image& reference, const Options& options, metrics::FlipEvaluator& flip);

// Applies the test's `smoke:` expectations to its findings, once every other judgement is made (oracle (b)'s
// settling included): for each precision that says `smoke: REASON`, its null-passes and divergence-no-bound
// findings become one notice "smoke" that quotes REASON; a smoke precision with neither finding has force, and
// gets the error "stale-smoke" (drop the key).
void accept_smoke(const testfile::TestFile& test, const std::string& test_id, std::vector<Finding>& findings);

}  // namespace mpshade::conformance::lint
