// Triage of one scene at one precision: the three oracles' numbers (case_evaluation.h) and, for an oracle
// over its bound, where it first goes wrong. `mpshade triage` prints this.
//
// - (a) compiler error over its bound: the first shader statement (by line, in source order) after which the
//   reference's FB and the exact simulator's FB after the last pass tagged with that line differ by more than
//   the bound, with both values at the worst pixel.
// - (b) executor error over its bound: the first executed pass whose GL framebuffer differs from the emulating
//   simulator's by more than the bound for that many passes, with its index, kind, GL state and source line,
//   and the pictures after it.
// Requires a current gl::OffscreenContext.
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "conformance/runner/case_evaluation.h"
#include "core/image/image.h"
#include "core/pass/pass_text.h"
#include "core/scene/scene.h"
#include "core/scene/texture.h"
#include "core/select/target.h"
#include "core/testfile/test_file.h"

namespace mpshade::conformance {

struct TriageSettings {
  std::string target{select::default_target_name};  // what the shaders compile for
  Precision precision = Precision::fp32;
  // Run these programs (a pass-list file) instead of the compiler's for the request's shaders.
  std::optional<std::vector<pass::RunnableProgram>> given_programs;
  // A test file's expectation for the precision judges (c); without one, (c) is only measured.
  std::optional<testfile::Expectation> expectation;
  scene::TextureResolver resolve_texture;
};

struct StatementBlame {
  std::string file;  // the file the passes of that line name
  int line = 0;
  OracleCheck check;  // reference (expected) against the exact simulator (actual) after that statement
};

struct PassBlame {
  int execution = 0;        // passes executed before it (loop bodies count once per iteration)
  std::size_t program = 0;  // which of the programs (surface shaders in turn)
  int pass_index = 0;
  std::string kind;       // geom, copy, copytex, query, clear
  std::string pass_text;  // the pass as the pass-list text spells it: its whole GL state
  pass::SourceOrigin origin;
  OracleCheck check;  // emulated simulator (expected) against GL (actual) after that pass, in format units
  image::Image simulator, gl, heatmap;  // after that pass; heatmap: error / bound per pixel (worst channel)
};

struct TriageReport {
  OracleCheck compiler, executor;
  CaseEvaluation evaluation;  // (c) and the whole verdict
  int pass_count = 0;
  std::optional<StatementBlame> statement;  // when (a) is over its bound and a statement is to blame
  std::optional<PassBlame> pass;            // when (b) is over its bound
  image::Image reference, simulator_exact, simulator_emulated, gl;
  std::string messages;  // compiler warnings, if any
  bool holds() const { return compiler.holds() && executor.holds(); }
};

// Shader, scene and pass-list problems are the returned string (complete lines, ready to print).
std::variant<TriageReport, std::string> triage(const scene::SceneRequest& request, const TriageSettings& settings);

}  // namespace mpshade::conformance
