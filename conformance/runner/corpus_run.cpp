// Selecting, running and judging the cases of a corpus (see corpus_run.h).
#include "conformance/runner/corpus_run.h"

#include <algorithm>
#include <optional>
#include <regex>

#include "conformance/runner/corpus_index.h"

namespace mpshade::conformance {

CaseOutcome outcome_against_baseline(const CaseResult& result, const BaselineRule* rule) {
  const bool good = case_status_is_good(result.status);
  if (!rule) return good ? CaseOutcome::as_expected : CaseOutcome::unexpected_failure;
  if (rule->flake) return good ? CaseOutcome::as_expected : CaseOutcome::known_flake;
  if (good) return CaseOutcome::unexpected_pass;
  return result.status == rule->expected ? CaseOutcome::expected_failure : CaseOutcome::unexpected_failure;
}

std::variant<std::vector<CaseResult>, std::string> run_corpus(const CorpusRunOptions& options) {
  std::vector<Precision> precisions = options.precisions;
  if (precisions.empty()) precisions.assign(all_precisions.begin(), all_precisions.end());
  std::optional<std::regex> filter;
  if (!options.filter.empty()) {
    try {
      filter.emplace(options.filter, std::regex::ECMAScript);
    } catch (const std::regex_error& failure) {
      return "--filter '" + options.filter + "': not a regular expression (" + failure.what() + ")";
    }
  }

  CorpusListing listing = list_corpus(options.corpus);
  if (!listing.errors.empty()) {
    std::string problems;
    for (const std::string& problem : listing.errors) problems += (problems.empty() ? "" : "\n") + problem;
    return problems;
  }

  std::vector<WorkItem> selected;
  std::vector<int> lut_sizes = options.lut_sizes;
  if (lut_sizes.empty()) lut_sizes.push_back(0);
  std::vector<select::CostModel> cost_models = options.cost_models;
  if (cost_models.empty()) cost_models.push_back(select::CostModel::passes);
  std::vector<std::string> targets = options.targets;
  if (targets.empty()) targets.push_back(options.target);
  for (const CorpusEntry& entry : listing.entries) {
    if (!options.test_ids.empty() &&
        std::find(options.test_ids.begin(), options.test_ids.end(), entry.id) == options.test_ids.end())
      continue;
    WorkItem item{entry.path, entry.id, {}};
    if (options.quick) {
      auto read = testfile::read_test_file(entry.path);
      const auto* test = std::get_if<testfile::TestFile>(&read);
      if (test && !test->quick) continue;
    }
    for (Precision precision : precisions) {
      std::string name = entry.id + "/" + std::string(precision_name(precision));
      if (filter && !std::regex_search(name, *filter)) continue;
      for (const std::string& target : targets)
        for (int lut_size : lut_sizes)
          for (select::CostModel cost_model : cost_models)
            item.configurations.push_back({precision, lut_size, cost_model, target});
    }
    if (!item.configurations.empty()) selected.push_back(std::move(item));
  }
  for (const std::string& id : options.test_ids)
    if (std::none_of(selected.begin(), selected.end(), [&](const WorkItem& item) { return item.id == id; }))
      return "test '" + id + "': not in the corpus '" + options.corpus + "' (or not kept by --filter, --quick)";
  if (selected.empty()) return "no test of '" + options.corpus + "' matches (see --filter, --precision, --quick)";

  std::vector<WorkItem> items = std::move(selected);
  for (const Shard& shard : options.shards) {
    if (shard.count <= 1) continue;
    std::vector<std::string> ids;
    for (const WorkItem& item : items) ids.push_back(item.id);
    std::vector<int> assigned = assign_shards(ids, shard.count, options.shard_seconds);
    std::vector<WorkItem> part;
    for (std::size_t i = 0; i < items.size(); ++i)
      if (assigned[i] == shard.index) part.push_back(std::move(items[i]));
    items = std::move(part);
  }
  if (items.empty()) return std::vector<CaseResult>{};  // more shards than tests: this one has none

  CaseRunnerOptions runner_options;
  runner_options.artifact_directory = options.artifacts;
  runner_options.warm_frames = options.warm_frames;
  runner_options.fold_identical_programs = options.fold_identical_programs;
  runner_options.image_directory = options.image_directory;
  CaseFunctionFactory factory = options.case_function ? options.case_function : case_runner_factory(runner_options);
  SupervisorOptions supervision;
  supervision.jobs = options.jobs;
  supervision.timeout_seconds = options.timeout_seconds;
  supervision.memory_limit_bytes = options.memory_limit_bytes;
  // Each result names the target it ran on (a sweep runs several): its baseline rule is that target's.
  auto judge = [&](CaseResult& result) {
    const BaselineRule* rule =
        options.baseline ? options.baseline->rule_for(result.target, result.precision, result.test_id) : nullptr;
    result.outcome = outcome_against_baseline(result, rule);
  };
  supervision.on_result = [&](const CaseResult& result, std::size_t done, std::size_t total) {
    CaseResult judged = result;
    judge(judged);
    if (options.on_result) options.on_result(judged, done, total, false);
  };
  auto outcome = run_supervised(items, factory, supervision);
  if (const auto* problem = std::get_if<std::string>(&outcome)) return *problem;
  std::vector<CaseResult> results = std::move(std::get<std::vector<CaseResult>>(outcome));
  for (CaseResult& result : results) judge(result);

  // Unexpected failures run once more, each in a fresh worker: a pass then is a flake, not a pass.
  if (!options.rerun_failures) return results;
  std::vector<std::size_t> rerun_indices;
  std::vector<WorkItem> rerun_items;
  std::map<std::string, const WorkItem*> item_by_id;
  for (const WorkItem& item : items) item_by_id[item.id] = &item;
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (results[i].outcome != CaseOutcome::unexpected_failure) continue;
    const WorkItem& item = *item_by_id.at(results[i].test_id);
    rerun_items.push_back({item.path, item.id, {results[i].configuration()}});
    rerun_indices.push_back(i);
  }
  if (rerun_items.empty()) return results;
  supervision.jobs = std::min<int>(options.jobs, static_cast<int>(rerun_items.size()));
  supervision.on_result = [&](const CaseResult& result, std::size_t done, std::size_t total) {
    if (options.on_result) options.on_result(result, done, total, true);
  };
  auto rerun = run_supervised(rerun_items, factory, supervision);
  if (const auto* problem = std::get_if<std::string>(&rerun)) return *problem;
  std::vector<CaseResult>& second = std::get<std::vector<CaseResult>>(rerun);
  for (std::size_t k = 0; k < rerun_indices.size(); ++k) {
    CaseResult& first = results[rerun_indices[k]];
    if (!case_status_is_good(second[k].status)) continue;  // failed again: the first result stands
    CaseStatus first_status = first.status;
    first = std::move(second[k]);
    first.outcome = CaseOutcome::flake;
    first.first_status = first_status;
  }
  return results;
}

}  // namespace mpshade::conformance
