// The verdict of one conformance case from the three oracles (docs/ARCHITECTURE.md, "Three oracles"):
// (a) compiler error, the pass simulator run exact against the fp64 reference; (b) executor error, the GL
// image against the simulator emulating the precision; (c) precision loss, the GL image against the
// reference, judged by the test file's expectation for that precision (corpus/README.md, "[expect P ...]").
// Pure: no GL, no files, so the rule that decides pass / expected divergence / fail is tested on hand-made
// images.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "conformance/metrics/flip.h"
#include "conformance/metrics/numeric.h"
#include "core/image/image.h"
#include "core/pass/pass.h"
#include "core/support/precision.h"
#include "core/testfile/test_file.h"

namespace mpshade::conformance {

// The verdicts of a case, after dEQP's statuses. The first four come from rendering and judging the case;
// the last four from the corpus runner's supervision of the worker process that ran it
// (conformance/runner/supervised_run.h).
enum class CaseStatus {
  pass,                 // every bound of the expectation holds
  expected_divergence,  // the expectation declares a divergence (with its reason), and its bounds hold
  fail,                 // a bound or the non-finite rule is violated
  error,                // the test could not be rendered (a shader, scene or driver problem)
  crash,                // the worker died while running the case (a signal, or an internal error of mpshade)
  timeout,              // the case ran longer than the per-case timeout; its worker was killed
  resource_error,       // the case ran out of memory (the worker's limit, or the kernel killed it)
  not_supported,        // the target cannot run the case (no target refuses a case this way yet)
};
inline constexpr CaseStatus all_case_statuses[] = {CaseStatus::pass,           CaseStatus::expected_divergence,
                                                   CaseStatus::fail,           CaseStatus::error,
                                                   CaseStatus::crash,          CaseStatus::timeout,
                                                   CaseStatus::resource_error, CaseStatus::not_supported};
// "pass", "expected-divergence", "fail", "error", "crash", "timeout", "resource-error", "not-supported".
std::string_view case_status_name(CaseStatus status);
std::optional<CaseStatus> parse_case_status(std::string_view name);
// Whether the status is a good result: pass, an expected divergence, or not supported (nothing to judge).
bool case_status_is_good(CaseStatus status);

// An fp64 picture as the reference and the simulator make them: RGBA per pixel, row-major, bottom row first.
struct Fp64Picture {
  int width = 0;
  int height = 0;
  const std::vector<std::array<double, 4>>* pixels = nullptr;
};

enum class Oracle { compiler, executor, precision };
std::string_view oracle_name(Oracle oracle);  // "compiler", "executor", "precision"

// One oracle's comparison: the worst value over every pixel and channel, and its bound.
struct OracleCheck {
  // compiler: |simulated − reference| / max(1, |reference|) (absolute up to 1, relative beyond); executor:
  // |GL − emulated| in format units (format_unit). A differing NaN/Inf class counts as infinite.
  double error = 0;
  double bound = 0;
  int x = -1, y = -1, channel = -1;  // where the worst value is (top row first); −1 when nothing differs
  double expected = 0, actual = 0;   // reference (or emulated simulation) and simulation (or GL) there
  bool holds() const { return error <= bound; }
};

// (a): the exact simulation against the reference.
OracleCheck compiler_check(const Fp64Picture& reference, const Fp64Picture& exact_simulation, double bound);
// (b): the GL image (top row first) against the emulating simulation.
OracleCheck executor_check(const Fp64Picture& emulated_simulation, const image::Image& gl, Precision precision,
                           double bound);
// (b) on a GL framebuffer read back as fp64 (bottom row first).
OracleCheck executor_check(const Fp64Picture& emulated_simulation, const Fp64Picture& gl, Precision precision,
                           double bound);
// An image's pixels (top row first) as fp64, bottom row first.
std::vector<std::array<double, 4>> bottom_first_pixels(const image::Image& image);

// One unit of the format at a value's magnitude: rgba8 1/255; fp16 and fp32 the ulp of |value|, but never
// less than 2⁻²³ (binary32's ulp of 1: the GPU's arithmetic on unit-scale inputs is absolute below 1).
double format_unit(Precision precision, double value);

// The bound of (a) for these programs: binary64 noise (1e-9, scaled as the error is) plus, for every lookup
// math table a pass reads, the table's interpolation error (table_interpolation_bound) — the only
// approximation the compiler makes on purpose (core/select/README.md, "Error"). A shader's own table
// (pass::user_table_prefix) adds only the binary32 storage of its entries (2⁻²³ of the largest): the
// reference interpolates it as the passes do. What each read injects is carried through the later passes'
// gains (colour matrices, later tables' slopes, scales; first-order propagation, case_evaluation.cpp).
double compiler_error_bound(const std::vector<const pass::PassProgram*>& programs);
// The linear interpolation error of a table's entries, bounded from the entries alone: within a cell where f
// is monotone, f lies between the two entries, so |f − interpolation| ≤ the step; where f turns inside a
// cell, the overshoot is ≈ h²/8·|f''| ≈ |second difference|/8, so the step plus the largest second
// difference bounds every cell. Multiplied by 4 for the gain of the passes after the lookup (a Newton step
// multiplies b·r by 2 and a; sums of up to four terms in the corpus).
double table_interpolation_bound(const pass::LookupTable& table);
// The bound of (b): a few format units per pass (4 per pass run, at least 8), plus for every lookup pass of
// the programs its table's largest step / 256 (llvmpipe filters with 8-bit weights, the emulation exactly),
// in units at 1; 4·(e − 1) units per specular(e) pass; per texture read the binary32 rounding of its
// coordinate (texture size · largest texel step · 2⁻²⁰); and what the later passes' gains add to all these.
double executor_error_bound(const std::vector<const pass::PassProgram*>& programs, int pass_count, Precision precision);

struct CaseEvaluation {
  CaseStatus status = CaseStatus::pass;
  std::optional<OracleCheck> compiler;         // (a); absent when the simulator did not run
  std::optional<OracleCheck> executor;         // (b); absent when the simulator did not run
  bool precision_holds = true;                 // (c): every bound of the expectation and the non-finite rule hold
  std::vector<Oracle> disagreeing;             // the oracles whose check failed, in the order (a), (b), (c)
  std::map<testfile::Metric, double> metrics;  // every metric, bounded or not
  metrics::NonFiniteCensus census;
  double psnr = 0;          // dB with peak 1 (metrics::numeric_metrics), reported, never bounded
  metrics::Plane flip_map;  // LDR-FLIP per pixel, for the heatmap of a failure
  std::string explanation;  // for a failure: each violated bound with its value; empty otherwise
};

// Computes every metric of the two images (same size) and judges them (c). `flip` is reused across calls.
CaseEvaluation evaluate_case(const image::Image& reference, const image::Image& test, Precision precision,
                             const testfile::Expectation& expectation, metrics::FlipEvaluator& flip);

// Adds (a) and (b) to an evaluation of (c) and decides the status again: (b) must hold in every case,
// declared divergences included; (a) must hold unless the expectation declares a divergence (a declared
// divergence may be the compiler's: e.g. normalize of a short vector, core/select/README.md), and is
// reported either way. Each violation is explained on its own line naming its oracle.
void add_oracle_checks(CaseEvaluation& evaluation, const OracleCheck& compiler, const OracleCheck& executor,
                       const testfile::Expectation& expectation);

// The reference as the precision's framebuffer would store it, value by value (stored-max-abs compares
// with this): rgba8 clamps to [0,1] and rounds to k/255, fp16 rounds toward zero to binary16 as llvmpipe
// does, fp32 rounds to binary32.
image::Image stored_reference(const image::Image& reference, Precision precision);

}  // namespace mpshade::conformance
