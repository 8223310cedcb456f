// The shader test file: one test per file, a sectioned text file in the spirit of piglit's shader_test.
// This is the one reader (and the one writer) of the format; every tool that takes a test file —
// `mpshade ref`, `mpshade render`, `mpshade conform`, the GoogleTest conformance runner and the corpus
// generator — goes through it. The format is documented, section by section, in corpus/README.md.
//
//   [test]                      purpose: one line; dialect: isl | isl+; quick: yes | no; constant: reason
//   [scene]                     size, geometry, light (repeatable), param (repeatable), frame
//   [surface]                   ISL source of a surface shader (repeatable: applied in turn)
//   [light-shader at X,Y,Z]     ISL source of a light shader, placed by the optional "at"
//   [expect rgba8 fp16 fp32]    per precision: bounds against the reference, NaN rule, or a divergence
//
// Malformed files are errors naming file:line:col and saying what fits; nothing is guessed.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "core/scene/scene.h"
#include "core/support/precision.h"

namespace mpshade::testfile {

// A metric the expectation bounds. Each compares the multipass image with the reference over the
// channel values finite in both (conformance/metrics/README.md has the formulas).
enum class Metric {
  max_abs,         // max |test − ref|
  mean_abs,        // mean |test − ref|
  rmse,            // √ mean (test − ref)²
  flip_mean,       // LDR-FLIP, mean over the pixels
  stored_max_abs,  // max |test − store(ref)|: ref as the precision's framebuffer would store it (clamp,
                   // round): what is left once the format's own behaviour is accounted for
};
inline constexpr std::array<Metric, 5> all_metrics = {Metric::max_abs, Metric::mean_abs, Metric::rmse,
                                                      Metric::flip_mean, Metric::stored_max_abs};
std::string_view metric_name(Metric metric);  // "max-abs", "mean-abs", "rmse", "flip-mean", "stored-max-abs"
std::optional<Metric> parse_metric(std::string_view name);

// What may be non-finite in the multipass image.
enum class NonFiniteRule {
  reference,  // default: a non-finite value only where the reference has one (the census rule)
  forbid,     // every value finite, even where the reference is not (e.g. a format that saturates)
  match,      // non-finite exactly where the reference is, with the same class (NaN or ±Inf)
};
std::string_view non_finite_rule_name(NonFiniteRule rule);  // "reference", "forbid", "match"

struct Bound {
  Metric metric = Metric::max_abs;
  double limit = 0;
  int line = 0;
};

// One precision's expectation. With `divergence`, the precision is known to lose (the reason says why):
// the case then counts as an expected divergence, and its bounds (often stored-max-abs) still hold.
struct Expectation {
  std::vector<Bound> bounds;
  NonFiniteRule non_finite = NonFiniteRule::reference;
  std::optional<std::string> divergence;
  // `passes: gl12 12, combiners 10, glsl 1`: the passes the compiled shaders take on each named target at this
  // precision, exactly (as Mesa's shader-db tracks instruction counts): a change either way fails the case until
  // the file is updated. Targets not named are not checked.
  std::map<std::string, int> passes;
  int passes_line = 0;
  int line = 0;  // of the [expect ...] header
};

struct ShaderSection {
  std::string source;                    // the section's text, exactly as in the file
  int first_line = 0;                    // file line of the source's first line
  std::optional<scene::Vec3> placement;  // light shaders: "at X,Y,Z" (direction toward / position)
};

struct TestFile {
  std::string path;  // as given to the reader (diagnostics and shader sources are named by it)

  // [test]
  std::string purpose;
  std::string dialect = "isl";  // "isl" or "isl+"
  bool quick = false;           // member of the conformance.quick subset
  // Why the reference is spatially trivial (one value, or one colour on the background), when it is on
  // purpose; the corpus lint (conformance/lint) refuses a trivial reference without it.
  std::optional<std::string> constant;

  // [scene], as written (validated by the reader with core/scene/scene_settings.h)
  std::string size = "32x32";
  std::string geometry = "quad";
  std::vector<std::string> lights;      // ambient[:R,G,B], distant:X,Y,Z[:R,G,B], point:X,Y,Z[:R,G,B]
  std::vector<std::string> parameters;  // NAME=VALUE
  int frame = 0;

  std::vector<ShaderSection> surfaces;       // applied in turn
  std::vector<ShaderSection> light_shaders;  // lights after those of [scene]

  std::array<std::optional<Expectation>, 3> expectations;  // indexed by Precision

  const Expectation& expectation(Precision precision) const;  // present in every file the reader accepts
};

struct ReadFailure {
  std::vector<std::string> errors;  // "file:line:col: error: message", in file order
  std::string render() const;       // one error per line
};

// Reads and validates a test file. A file that cannot be read is a ReadFailure too.
std::variant<TestFile, ReadFailure> read_test_file(const std::string& path);
// The same on text in memory; `path` names it in errors and shader sources.
std::variant<TestFile, ReadFailure> parse_test_file(const std::string& path, std::string_view text);

// The canonical text of a test file (what the corpus generator writes): parse_test_file of it gives
// back an equal TestFile, line numbers aside. Shader sources are written as they are; a source line
// that starts with '[' is not allowed (it would begin a section) and is an internal error.
std::string format_test_file(const TestFile& test);

// The scene a test file describes: surface shaders and light shaders are in-memory sources named by the
// test file's path and padded so that their diagnostics give the test file's line numbers.
scene::SceneRequest scene_request(const TestFile& test);

// Whether a file name is a test file (*.shader_test).
bool is_test_file_path(std::string_view path);

}  // namespace mpshade::testfile
