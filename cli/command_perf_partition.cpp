// mpshade perf partition: the partition gap of target glsl under --limits over the corpus — the passes of the
// greedy partition against the fewest an exhaustive search finds, for every surface shader small enough to search
// (perf/partition_gap.h). Compile only, no OpenGL.
#include <cstdio>
#include <memory>

#include "cli/compiler_options.h"
#include "cli/exit_codes.h"
#include "cli/perf_commands.h"
#include "perf/partition_gap.h"

namespace mpshade::cli {

namespace {

struct PartitionOptions {
  std::string corpus = "corpus";
  std::string limits;
  std::string precision = "fp32";
};

int run_partition(const PartitionOptions& options) {
  const auto limits = std::get<select::ProgramLimits>(select::parse_program_limits(options.limits));
  auto measured = perf::measure_partition_gap(options.corpus, limits, *parse_precision(options.precision));
  if (const auto* problem = std::get_if<std::string>(&measured)) return perf_error("partition", *problem);
  const perf::PartitionGap& gap = std::get<perf::PartitionGap>(measured);
  for (const std::string& error : gap.errors) std::fprintf(stderr, "%s\n", error.c_str());
  std::fputs(perf::format_partition_gap(gap, limits).c_str(), stdout);
  return gap.errors.empty() ? exit_success : exit_failure;
}

}  // namespace

Command add_perf_partition_command(CLI::App& perf) {
  auto options = std::make_shared<PartitionOptions>();
  CLI::App* app = perf.add_subcommand(
      "partition", "Target glsl's greedy partition under --limits against the exhaustive optimum, over the corpus");
  app->footer(
      "Compiles every corpus test for target glsl (no OpenGL) and partitions each surface shader whose program\n"
      "exceeds --limits, greedily (what --target glsl --limits does) and, for programs without control flow and\n"
      "with at most 12 cut candidates, by exhaustive search over every cut set and pass boundary. Prints the totals\n"
      "as Markdown and each shader where the greedy partition makes more passes than the fewest.\n"
      "Exit status: 0 done, 1 a test did not compile, 2 usage errors.");
  app->add_option("--corpus", options->corpus, "Corpus folder")->capture_default_str()->type_name("DIR");
  add_limits_option(*app, options->limits, "")->required();
  app->add_option("--precision", options->precision, "The precision the shaders compile at")
      ->check(CLI::IsMember({"rgba8", "fp16", "fp32"}))
      ->capture_default_str();
  return {app, [options] { return run_partition(*options); }};
}

}  // namespace mpshade::cli
