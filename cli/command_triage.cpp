// mpshade triage: whose fault is a wrong image? Renders one scene (a test file or the scene options) at one
// precision with the three oracles (conformance/runner/triage.h) and prints the three buckets: (a) compiler
// error (exact simulator vs reference), (b) executor error (GL vs emulating simulator), (c) precision loss
// (GL vs reference). For (a) over its bound it names the first shader statement whose FB differs; for (b) the
// first pass whose GL output differs, with its state, and writes the pictures after it into --artifacts.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/command.h"
#include "cli/compiler_options.h"
#include "cli/exit_codes.h"
#include "cli/scene_options.h"
#include "conformance/runner/case_report.h"
#include "conformance/runner/triage.h"
#include "core/gl/offscreen_context.h"
#include "core/image/exr_file.h"
#include "core/pass/pass_list_reader.h"
#include "core/support/user_error.h"
#include "core/textures/texture_files.h"

namespace mpshade::cli {

namespace {

struct TriageOptions {
  SceneOptions scene;
  std::string precision;
  std::string target{select::default_target_name};
  std::string passes;
  bool json = false;
  std::string artifacts;
};

int error(const std::string& message) {
  std::fprintf(stderr, "mpshade triage: error: %s\n", message.c_str());
  return exit_failure;
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

std::string where(const conformance::OracleCheck& check, const char* expected, const char* actual) {
  if (check.x < 0) return "";
  return " at (" + std::to_string(check.x) + ", " + std::to_string(check.y) + ") " + "RGBA"[check.channel] + ": " +
         expected + " " + number(check.expected) + ", " + actual + " " + number(check.actual);
}

std::string origin_text(const pass::SourceOrigin& origin) {
  return origin.file.empty() ? std::string("@compiler") : origin.file + ":" + std::to_string(origin.line);
}

int run_triage(const TriageOptions& options, bool scene_flags) {
  if (!options.scene.test_file.empty() && scene_flags)
    return report_usage_error(
        "triage", "a test file gives the scene itself: give TESTFILE or --shader and the scene options, not both");
  if (options.scene.test_file.empty() && options.scene.shader_paths.empty())
    return report_usage_error(
        "triage",
        "no --shader (or TESTFILE) given: the reference needs the shader even when --passes gives the passes");
  auto built = build_scene(options.scene);
  if (const auto* problem = std::get_if<std::string>(&built)) return error(*problem);
  const scene::SceneRequest& request = std::get<scene::SceneRequest>(built);

  conformance::TriageSettings settings;
  settings.target = options.target;
  settings.precision = *parse_precision(options.precision);
  settings.resolve_texture = textures::texture_resolver(request.scene.texture_directory);
  if (!options.scene.test_file.empty()) {
    auto test = testfile::read_test_file(options.scene.test_file);
    if (const auto* test_file = std::get_if<testfile::TestFile>(&test))
      settings.expectation = test_file->expectation(settings.precision);
  }
  if (!options.passes.empty()) {
    auto read = pass::read_pass_list_file(options.passes);
    if (const auto* problem = std::get_if<std::string>(&read)) {
      std::fprintf(stderr, "%s\n", problem->c_str());
      return exit_failure;
    }
    settings.given_programs = std::move(std::get<std::vector<pass::RunnableProgram>>(read));
  }
  if (!options.artifacts.empty()) {
    std::error_code ignored;
    std::filesystem::create_directories(options.artifacts, ignored);
    if (!std::filesystem::is_directory(options.artifacts, ignored))
      return error("--artifacts '" + options.artifacts + "': cannot create the folder");
  }

  gl::OffscreenContext context;
  std::variant<conformance::TriageReport, std::string> triaged;
  try {
    triaged = conformance::triage(request, settings);
  } catch (const UserError& failure) {
    return error(failure.what());
  }
  if (const auto* failure = std::get_if<std::string>(&triaged)) {
    std::fputs(failure->c_str(), stderr);
    return error("nothing triaged");
  }
  const conformance::TriageReport& report = std::get<conformance::TriageReport>(triaged);
  std::fputs(report.messages.c_str(), stderr);

  std::vector<std::string> written;
  if (!options.artifacts.empty()) {
    std::filesystem::path folder(options.artifacts);
    std::vector<std::pair<std::string, const image::Image*>> images = {
        {"reference.exr", &report.reference},
        {"simulator_exact.exr", &report.simulator_exact},
        {"simulator_emulated.exr", &report.simulator_emulated},
        {"gl.exr", &report.gl}};
    if (report.pass) {
      images.emplace_back("pass_simulator.exr", &report.pass->simulator);
      images.emplace_back("pass_gl.exr", &report.pass->gl);
      images.emplace_back("pass_heatmap.exr", &report.pass->heatmap);
    }
    try {
      for (const auto& [name, picture] : images) {
        image::write_exr(*picture, folder / name);
        written.push_back((folder / name).string());
      }
    } catch (const UserError& failure) {
      return error("--artifacts: " + std::string(failure.what()));
    }
  }

  const auto& metrics = report.evaluation.metrics;
  if (options.json) {
    nlohmann::json json = {{"precision", options.precision},
                           {"passes", report.pass_count},
                           {"compiler", conformance::oracle_check_json(report.compiler)},
                           {"executor", conformance::oracle_check_json(report.executor)},
                           {"precision_loss",
                            {{"max_abs", metrics.at(testfile::Metric::max_abs)},
                             {"flip_mean", metrics.at(testfile::Metric::flip_mean)},
                             {"holds", report.evaluation.precision_holds},
                             {"judged", settings.expectation.has_value()}}},
                           {"holds", report.holds()},
                           {"artifacts", written}};
    if (report.statement)
      json["compiler"]["statement"] = {{"file", report.statement->file},
                                       {"line", report.statement->line},
                                       {"check", conformance::oracle_check_json(report.statement->check)}};
    if (report.pass)
      json["executor"]["pass"] = {{"execution", report.pass->execution},
                                  {"program", report.pass->program},
                                  {"index", report.pass->pass_index},
                                  {"kind", report.pass->kind},
                                  {"state", report.pass->pass_text},
                                  {"origin", origin_text(report.pass->origin)},
                                  {"check", conformance::oracle_check_json(report.pass->check)}};
    std::printf("%s\n", json.dump(2).c_str());
  } else {
    std::printf("(a) compiler  (simulator exact vs reference): %s, error %s, bound %s%s\n",
                report.compiler.holds() ? "holds" : "OVER", number(report.compiler.error).c_str(),
                number(report.compiler.bound).c_str(), where(report.compiler, "reference", "simulator").c_str());
    if (report.statement)
      std::printf("    first statement whose FB differs: %s:%d,%s\n", report.statement->file.c_str(),
                  report.statement->line, where(report.statement->check, "reference", "simulator").c_str());
    else if (!report.compiler.holds())
      std::printf("    no single statement's FB differs beyond the bound: the difference appears at the end\n");
    std::printf("(b) executor  (GL vs simulator emulating %s): %s, error %s format units, bound %s%s\n",
                options.precision.c_str(), report.executor.holds() ? "holds" : "OVER",
                number(report.executor.error).c_str(), number(report.executor.bound).c_str(),
                where(report.executor, "simulator", "GL").c_str());
    if (report.pass)
      std::printf(
          "    first pass whose GL output differs: pass %d of program %zu (execution %d), %s, %s\n      %s\n"
          "     %s\n",
          report.pass->pass_index, report.pass->program, report.pass->execution, report.pass->kind.c_str(),
          origin_text(report.pass->origin).c_str(), report.pass->pass_text.c_str(),
          where(report.pass->check, "simulator", "GL").c_str());
    std::printf("(c) precision (GL vs reference): max abs %s, mean FLIP %s%s\n",
                number(metrics.at(testfile::Metric::max_abs)).c_str(),
                number(metrics.at(testfile::Metric::flip_mean)).c_str(),
                settings.expectation
                    ? (report.evaluation.precision_holds ? ", within the test's bounds" : ", OVER the test's bounds")
                    : " (no test file: not judged)");
    for (const std::string& path : written) std::printf("wrote %s\n", path.c_str());
  }
  return report.holds() ? exit_success : exit_failure;
}

}  // namespace

Command add_triage_command(CLI::App& parent) {
  auto options = std::make_shared<TriageOptions>();
  CLI::App* app =
      parent.add_subcommand("triage", "Say whose fault an image's error is: compiler, executor or precision");
  app->footer(
      "Runs the scene on the three oracles and prints three buckets: (a) compiler error, the pass simulator\n"
      "run exact against the fp64 reference (bound: binary64 noise plus the lookup tables' interpolation\n"
      "error); (b) executor error, GL against the simulator emulating the precision (bound: a few format\n"
      "units per pass); (c) precision loss, GL against the reference (judged by a test file's bounds).\n"
      "When (a) is over, the first shader line after which the reference's FB and the simulator's differ;\n"
      "when (b) is over, the first pass whose GL output differs (index, kind, state, line), with the images\n"
      "after it in --artifacts DIR. --passes FILE runs a pass list (mpshade compile -o, any target) instead\n"
      "of the compiler's; the shader still gives the reference.\n"
      "Exit status: 0 (a) and (b) hold, 1 one of them does not or an input error, 2 usage errors.");
  add_scene_options(*app, options->scene);
  app->add_option("--precision", options->precision, "Framebuffer precision: rgba8, fp16 or fp32")
      ->required()
      ->check(CLI::IsMember({"rgba8", "fp16", "fp32"}));
  add_target_option(*app, options->target);
  app->add_option("--passes", options->passes, "Run this pass-list file instead of compiling the shaders")
      ->type_name("FILE.passes");
  app->add_flag("--json", options->json, "Print the buckets as JSON");
  app->add_option("--artifacts", options->artifacts,
                  "Write the reference, simulator and GL images (and those after the blamed pass) into DIR")
      ->type_name("DIR");
  return Command{app, [options, app] { return run_triage(*options, scene_flags_given(*app)); }};
}

}  // namespace mpshade::cli
