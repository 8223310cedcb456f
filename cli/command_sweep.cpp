// mpshade sweep: the precision-sweep report — every test × configuration (precision, isl+ table size, cost
// model) run through the conformance runner, or the JSON of an earlier `mpshade conform --json`; the advisor
// (reports/sweep_advisor.h) and the report folder (reports/sweep_report.h, reports/precision_sweep.h), written
// into a temporary folder beside DIR and renamed into place when complete.
#include <sys/utsname.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/corpus_options.h"
#include "cli/exit_codes.h"
#include "conformance/runner/case_report.h"
#include "conformance/runner/corpus_run.h"
#include "core/gl/format_probe.h"
#include "core/gl/gl_error.h"
#include "core/gl/offscreen_context.h"
#include "core/support/build_info.h"
#include "core/support/output_file.h"
#include "reports/precision_sweep.h"
#include "reports/sweep_advisor.h"
#include "reports/sweep_report.h"

namespace mpshade::cli {

namespace {

struct SweepOptions {
  CorpusOptions corpus;
  std::vector<std::string> tests;  // ids below the corpus root, or test files inside it
  std::string precision_list, lut_size_list, cost_model_list, target_list;
  std::string budget;
  int repetitions = 5;
  double time_tolerance = 0.05;
  std::string from;
  std::string output;
  int worst = 10;
  int gallery = 12;
};

int error(const std::string& message) {
  std::fprintf(stderr, "mpshade sweep: error: %s\n", message.c_str());
  return exit_failure;
}

std::string utc_now() {
  std::time_t now = std::time(nullptr);
  std::tm parts{};
  gmtime_r(&now, &parts);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &parts);
  return text;
}

std::string first_line_of(const std::string& path, const std::string& prefix) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line))
    if (prefix.empty() || line.rfind(prefix, 0) == 0) return prefix.empty() ? line : line.substr(line.find(':') + 2);
  return "";
}

// This process's command line as given (arguments with spaces quoted), from /proc/self/cmdline.
std::string command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string text, argument, line;
  while (std::getline(in, argument, '\0')) {
    bool plain = !argument.empty() && argument.find_first_of(" '\"$*?") == std::string::npos;
    line += (line.empty() ? "" : " ") + (plain ? argument : "'" + argument + "'");
  }
  return line;
}

std::string machine_description() {
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  utsname system{};
  ::uname(&system);
  std::string cpu = first_line_of("/proc/cpuinfo", "model name");
  return std::string(host) + ", " + system.sysname + " " + system.release + " " + system.machine + ", " +
         (cpu.empty() ? "unknown CPU" : cpu) + " × " + std::to_string(::sysconf(_SC_NPROCESSORS_ONLN));
}

std::string load_average() {
  std::string line = first_line_of("/proc/loadavg", "");
  std::size_t third = line.find(' ');
  for (int k = 0; k < 2 && third != std::string::npos; ++k) third = line.find(' ', third + 1);
  return line.substr(0, third);
}

// The GL renderer and the format probe of the extremes table, from a context of this process (made after
// every worker has ended: workers are forked before any context exists).
void probe_gl(reports::SweepReport& report) {
  try {
    gl::OffscreenContext context;
    report.provenance.gl_renderer = context.info().renderer + ", OpenGL " + context.info().version;
    const auto& cases = gl::format_probe_cases();
    std::vector<std::vector<gl::ProbeResult>> measured;
    for (Precision precision : all_precisions) measured.push_back(gl::probe_format(precision));
    for (std::size_t i = 0; i < cases.size(); ++i) {
      reports::ExtremesRow row{cases[i].name, cases[i].written, cases[i].additive, {}};
      for (const auto& results : measured) row.measured.push_back(results[i].read_back);
      report.extremes.push_back(row);
    }
  } catch (const gl::GlError& failure) {
    report.provenance.gl_renderer = std::string("(no OpenGL context: ") + failure.what() + ")";
  }
}

// Renders the worst offenders again, each in its configuration, writing their PNGs below `images`.
void render_gallery(reports::SweepReport& report, const SweepOptions& options, const std::string& corpus,
                    const std::filesystem::path& folder) {
  std::vector<conformance::WorkItem> items;
  for (const reports::GalleryEntry& entry : report.gallery) {
    std::filesystem::path path = std::filesystem::path(corpus) / (entry.test_id + ".shader_test");
    items.push_back({path.string(), entry.test_id, {entry.configuration}});
  }
  if (items.empty()) return;
  conformance::CaseRunnerOptions runner;
  runner.image_directory = (folder / "images").string();
  conformance::SupervisorOptions supervision;
  supervision.jobs = std::min<int>(options.corpus.jobs, static_cast<int>(items.size()));
  supervision.timeout_seconds = options.corpus.timeout_seconds;
  supervision.memory_limit_bytes = options.corpus.memory_limit_gib > 0
                                       ? static_cast<long long>(options.corpus.memory_limit_gib * (1LL << 30))
                                       : default_memory_limit_bytes(supervision.jobs);
  auto outcome = conformance::run_supervised(items, conformance::case_runner_factory(runner), supervision);
  const auto* results = std::get_if<std::vector<conformance::CaseResult>>(&outcome);
  if (!results) return;  // the gallery then says "(no image)"
  for (std::size_t i = 0; i < results->size() && i < report.gallery.size(); ++i) {
    const conformance::CaseResult& result = (*results)[i];
    reports::GalleryEntry& entry = report.gallery[i];
    for (const std::string& written : result.artifacts) {
      std::string relative = std::filesystem::relative(written, folder).string();
      if (relative.ends_with("reference.png")) entry.reference_png = relative;
      if (relative.ends_with("result.png")) entry.result_png = relative;
      if (relative.ends_with("flip_heatmap.png")) entry.heatmap_png = relative;
    }
  }
}

// Why `folder` may not be replaced by a report (nullopt: it may): it is not a folder, or it holds files that
// are not a report's.
std::optional<std::string> output_folder_problem(const std::filesystem::path& folder) {
  std::error_code failure;
  if (!std::filesystem::exists(folder, failure)) return std::nullopt;
  if (!std::filesystem::is_directory(folder, failure))
    return "-o '" + folder.string() + "': exists and is not a folder: give a folder for the report";
  for (const auto& entry : std::filesystem::directory_iterator(folder, failure))
    if (!reports::is_sweep_report_file(entry.path().filename().string()))
      return "-o '" + folder.string() + "': holds '" + entry.path().filename().string() +
             "', which is not part of a sweep report: give a new or empty folder, or an earlier report's";
  if (failure) return "-o '" + folder.string() + "': cannot list the folder: " + failure.message();
  return std::nullopt;
}

// Moves the complete report `staged` to `target`, replacing an earlier report there; the earlier one is
// removed only once the new one is in place.
std::optional<std::string> move_into_place(const std::filesystem::path& staged, const std::filesystem::path& target) {
  std::error_code failure;
  std::filesystem::path previous;
  if (std::filesystem::exists(target, failure)) {
    previous = target.parent_path() / ("." + target.filename().string() + ".previous-" + std::to_string(::getpid()));
    std::filesystem::rename(target, previous, failure);
    if (failure) return "-o '" + target.string() + "': cannot move the earlier report aside: " + failure.message();
  }
  std::filesystem::rename(staged, target, failure);
  if (failure) {
    std::string reason = failure.message();
    if (!previous.empty()) std::filesystem::rename(previous, target, failure);
    return "-o '" + target.string() + "': cannot move the report into place: " + reason;
  }
  if (!previous.empty()) std::filesystem::remove_all(previous, failure);
  return std::nullopt;
}

// The test ids of TEST... arguments: an id below the corpus root as is, a test file by its path in the corpus.
std::variant<std::vector<std::string>, std::string> test_ids(const std::vector<std::string>& tests,
                                                             const std::string& corpus) {
  std::vector<std::string> ids;
  std::error_code failure;
  const std::filesystem::path root = std::filesystem::weakly_canonical(corpus, failure);
  for (const std::string& test : tests) {
    if (!test.ends_with(".shader_test")) {
      ids.push_back(test);
      continue;
    }
    std::filesystem::path file = std::filesystem::weakly_canonical(test, failure);
    std::filesystem::path relative = file.lexically_relative(root);
    if (relative.empty() || relative.native().starts_with(".."))
      return "'" + test + "': not a test file inside the corpus '" + corpus + "' (give --corpus)";
    std::string id = relative.replace_extension().string();
    ids.push_back(id);
  }
  return ids;
}

int run_sweep(const SweepOptions& options) {
  // Usage first: every option is checked before minutes of running.
  auto usage = [](const std::string& message) { return report_usage_error("sweep", message); };
  CorpusOptions corpus_options = options.corpus;
  if (!options.precision_list.empty()) {
    if (!corpus_options.precisions.empty()) return usage("give --precisions or --precision, not both");
    auto parsed = reports::parse_precision_list(options.precision_list);
    if (const auto* problem = std::get_if<std::string>(&parsed)) return usage("--precisions: " + *problem);
    for (Precision precision : std::get<std::vector<Precision>>(parsed))
      corpus_options.precisions.emplace_back(precision_name(precision));
  }
  std::vector<int> lut_sizes;
  if (!options.lut_size_list.empty()) {
    auto parsed = reports::parse_lut_size_list(options.lut_size_list);
    if (const auto* problem = std::get_if<std::string>(&parsed)) return usage("--lut-sizes: " + *problem);
    lut_sizes = std::get<std::vector<int>>(parsed);
  }
  std::vector<select::CostModel> cost_models;
  if (!options.cost_model_list.empty()) {
    auto parsed = reports::parse_cost_model_list(options.cost_model_list);
    if (const auto* problem = std::get_if<std::string>(&parsed)) return usage("--cost-models: " + *problem);
    cost_models = std::get<std::vector<select::CostModel>>(parsed);
  }
  std::vector<std::string> targets;
  if (!options.target_list.empty()) {
    // --limits configures --target; a list names each configured target itself.
    if (options.corpus.target.find(':') != std::string::npos)
      return usage(
          "--limits configures --target, not --targets: name a limited target in the list, e.g. "
          "--targets gl12,glsl:instructions=20:textures=2");
    auto parsed = reports::parse_target_list(options.target_list);
    if (const auto* problem = std::get_if<std::string>(&parsed)) return usage("--targets: " + *problem);
    targets = std::get<std::vector<std::string>>(parsed);
  }
  reports::AdvisorSettings advisor;
  advisor.time_tolerance = options.time_tolerance;
  if (!options.budget.empty()) {
    auto parsed = reports::parse_budget(options.budget);
    if (const auto* problem = std::get_if<std::string>(&parsed)) return usage("--budget: " + *problem);
    advisor.budget = std::get<reports::Budget>(parsed);
  }
  if (!options.from.empty() && (!options.tests.empty() || !lut_sizes.empty() || !cost_models.empty()))
    return usage("--from summarises an earlier run: it takes no TEST, --lut-sizes or --cost-models");

  const std::filesystem::path target(options.output);
  if (auto problem = output_folder_problem(target)) return error(*problem);

  reports::SweepReport report;
  report.provenance.version = build_version();
  report.provenance.commit = build_commit();
  report.provenance.machine = machine_description();
  report.provenance.command = command_line();
  report.provenance.started = utc_now();
  report.budget = reports::budget_text(advisor.budget);
  report.time_tolerance = advisor.time_tolerance;
  std::string corpus = corpus_options.corpus;
  auto start = std::chrono::steady_clock::now();
  std::vector<conformance::CaseResult> results;
  if (!options.from.empty()) {
    auto read = conformance::read_run_document(options.from);
    if (const auto* problem = std::get_if<std::string>(&read)) return error("--from " + *problem);
    conformance::RunDocument& run = std::get<conformance::RunDocument>(read);
    results = std::move(run.cases);
    if (!run.corpus.empty()) corpus = run.corpus;
    if (results.empty()) return error("--from '" + options.from + "': holds no cases");
  } else {
    conformance::CorpusRunOptions run;
    if (auto problem = corpus_run_options(corpus_options, run)) return error(*problem);
    auto ids = test_ids(options.tests, corpus);
    if (const auto* problem = std::get_if<std::string>(&ids)) return error(*problem);
    run.test_ids = std::get<std::vector<std::string>>(ids);
    run.lut_sizes = lut_sizes;
    run.cost_models = cost_models;
    run.targets = targets;
    run.warm_frames = options.repetitions;
    run.fold_identical_programs = true;
    ProgressLine progress;  // failures are part of the report, not news: only the count is shown
    std::size_t failed = 0;
    run.on_result = [&](const conformance::CaseResult& result, std::size_t done, std::size_t total, bool rerun) {
      if (!rerun && conformance::case_outcome_is_unexpected(result.outcome)) ++failed;
      progress.update(done, total, failed, rerun);
    };
    run.rerun_failures = false;
    auto outcome = conformance::run_corpus(run);
    progress.finish();
    if (const auto* problem = std::get_if<std::string>(&outcome)) return error(*problem);
    results = std::move(std::get<std::vector<conformance::CaseResult>>(outcome));
  }

  // Every option with its value (defaults included): with the commit, what reproduces the report.
  nlohmann::json& recorded = report.provenance.options;
  recorded["corpus"] = corpus;
  recorded["tests"] = options.tests;
  recorded["precisions"] =
      corpus_options.precisions.empty() ? std::vector<std::string>{"rgba8", "fp16", "fp32"} : corpus_options.precisions;
  recorded["lut_sizes"] = lut_sizes.empty() ? nlohmann::json("the precision's default") : nlohmann::json(lut_sizes);
  nlohmann::json models = nlohmann::json::array();
  for (select::CostModel model : cost_models) models.push_back(std::string(select::cost_model_name(model)));
  recorded["cost_models"] = cost_models.empty() ? nlohmann::json("passes") : models;
  recorded["targets"] = options.target_list.empty() ? corpus_options.target : options.target_list;
  recorded["budget"] = report.budget;
  recorded["repetitions"] = options.repetitions;
  recorded["time_tolerance"] = options.time_tolerance;
  recorded["filter"] = corpus_options.filter;
  recorded["quick"] = corpus_options.quick;
  recorded["jobs"] = corpus_options.jobs;
  recorded["timeout"] = corpus_options.timeout_seconds;
  recorded["shard"] = corpus_options.shard;
  recorded["from"] = options.from;
  recorded["worst"] = options.worst;
  recorded["gallery"] = options.gallery;

  // The Markdown tables of precision_sweep.h cover the first table size and cost model only (one case per
  // test and precision, as they always have).
  std::vector<conformance::CaseResult> first_configuration;
  for (const conformance::CaseResult& result : results)
    if ((lut_sizes.empty() || result.lut_size == lut_sizes.front()) &&
        (cost_models.empty() || result.cost_model == cost_models.front()))
      first_configuration.push_back(result);
  const reports::PrecisionSweep sweep = reports::summarise_sweep(first_configuration, options.worst);
  report.advice = reports::advise(results, advisor);
  report.gallery = reports::worst_offenders(report.advice, options.gallery);
  report.results = std::move(results);

  // The whole report goes into a temporary folder beside DIR, renamed to DIR only when complete.
  std::error_code failure;
  const std::filesystem::path parent = target.has_parent_path() ? target.parent_path() : ".";
  std::filesystem::create_directories(parent, failure);
  const std::filesystem::path staged =
      parent / ("." + target.filename().string() + ".partial-" + std::to_string(::getpid()));
  std::filesystem::remove_all(staged, failure);
  std::filesystem::create_directories(staged, failure);
  if (failure || !std::filesystem::is_directory(staged))
    return error("-o '" + options.output + "': cannot create the folder " + staged.string() +
                 (failure ? ": " + failure.message() : ""));
  auto abandon = [&](const std::string& message) {
    std::error_code ignored;
    std::filesystem::remove_all(staged, ignored);
    return error(message);
  };
  render_gallery(report, options, corpus, staged);
  report.provenance.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report.provenance.load_average = load_average();
  probe_gl(report);

  const std::string markdown = reports::sweep_markdown(sweep, corpus) +
                               reports::advice_markdown(report.advice, report.budget, advisor.time_tolerance);
  if (!write_text_file_atomically(staged / "precision_sweep.md", markdown) ||
      !write_text_file_atomically(staged / "precision_sweep.json", reports::sweep_json(sweep, corpus).dump(1) + "\n"))
    return abandon("-o '" + options.output + "': cannot write the report files into " + staged.string());
  std::string page_problem = reports::write_sweep_page(report, staged.string());
  if (!page_problem.empty()) return abandon("-o '" + options.output + "': " + page_problem);
  if (auto problem = move_into_place(staged, target)) return abandon(*problem);

  // The headline table and the advice on stdout.
  std::fputs(markdown.substr(0, markdown.find("\n## Per category")).c_str(), stdout);
  std::fputs(reports::advice_markdown(report.advice, report.budget, advisor.time_tolerance).c_str(), stdout);
  std::printf("\n%zu cases of %zu tests in %.1f s (load average %s); wrote %s\n", report.results.size(),
              report.advice.tests.size(), report.provenance.wall_seconds, report.provenance.load_average.c_str(),
              (target / "index.html").c_str());
  return exit_success;
}

}  // namespace

Command add_sweep_command(CLI::App& parent) {
  auto options = std::make_shared<SweepOptions>();
  CLI::App* app = parent.add_subcommand(
      "sweep",
      "Write the precision-sweep report: what each configuration costs and loses, and the cheapest adequate one");
  app->footer(
      "Runs every selected test (TEST... ids or test files, or the whole --corpus) at every configuration:\n"
      "--precisions × --lut-sizes × --cost-models. A configuration whose compiled program equals an earlier one\n"
      "of the same test and precision (a table size for a test without tables, a cost model that chose the same\n"
      "passes) is folded into it, not rendered again. Each case: FLIP mean and max, max abs, PSNR, ULP, NaN/Inf\n"
      "counts against the fp64 reference; passes, MPix filled, median of --repetitions warm frames, memory.\n"
      "The advisor: per test the Pareto front of FLIP against time and the cheapest configuration meeting\n"
      "--budget (or the test's own [expect] bounds); per category the share of tests whose cheapest adequate\n"
      "precision is rgba8, fp16 or fp32 and what it saves against always fp32.\n"
      "Writes DIR/index.html (static; Chart.js copied in), sweep.json, sweep.csv, precision_sweep.md and .json and\n"
      "images/ of the worst offenders, into a temporary folder renamed to DIR when complete (DIR: new, empty or an\n"
      "earlier report). --from summarises an earlier `mpshade conform --json` instead (one configuration, cold\n"
      "GPU times). Failing cases are reported, not fatal.\n"
      "Example: mpshade sweep --precisions rgba8,fp16,fp32 --lut-sizes 256,1024 --cost-models passes,time -j2 -o out\n"
      "Exit status: 0 report written, 1 the corpus, a test or --from could not be read or the report written,\n"
      "2 usage errors.");
  add_corpus_options(*app, options->corpus);
  app->add_option("tests", options->tests, "Tests to sweep: ids below the corpus (language/add_beyond_one) or files")
      ->type_name("TEST");
  app->add_option("--precisions", options->precision_list, "Comma-separated precisions (default rgba8,fp16,fp32)")
      ->type_name("LIST");
  app->add_option("--lut-sizes", options->lut_size_list,
                  "Comma-separated isl+ table sizes, 2 to 65536 (default: the precision's own, 256 or 1024)")
      ->type_name("LIST");
  app->add_option("--cost-models", options->cost_model_list,
                  "Comma-separated cost models: passes, time (default passes)")
      ->type_name("LIST");
  app->add_option("--targets", options->target_list,
                  "Comma-separated targets (" + select::target_names_text() +
                      ", or glsl with limits as glsl:instructions=20:textures=2); every configuration runs on each")
      ->type_name("LIST");
  app->add_option("--budget", options->budget,
                  "What is adequate: METRIC=VALUE,... over max-abs, mean-abs, rmse, flip-mean, stored-max-abs "
                  "(default: each test's own [expect] bounds)")
      ->type_name("SPEC");
  app->add_option("--repetitions", options->repetitions, "Warm frames timed per case after the cold one")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app->add_option("--time-tolerance", options->time_tolerance,
                  "Times within this fraction of the fastest adequate configuration count as equal; among them the "
                  "lowest precision is the cheapest (a huge value, 1e9, picks by precision, passes and memory alone, "
                  "independent of timing noise)")
      ->check(CLI::Range(0.0, 1e9))
      ->capture_default_str()
      ->type_name("F");
  app->add_option("--from", options->from, "Summarise this `mpshade conform --json` file instead of running")
      ->type_name("RESULTS.json");
  app->add_option("--worst", options->worst, "Cases listed per precision under 'largest losses' (Markdown)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  app->add_option("--gallery", options->gallery, "Worst offenders shown with their images")
      ->check(CLI::Range(0, 200))
      ->capture_default_str();
  app->add_option("-o", options->output, "Folder for the report")->required()->type_name("DIR");
  return Command{app, [options] { return run_sweep(*options); }};
}

}  // namespace mpshade::cli
