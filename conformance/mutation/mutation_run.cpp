// The mutation-score run and its kill table (mutation_run.h).
#include "conformance/mutation/mutation_run.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <set>

#include "conformance/runner/case_report.h"
#include "conformance/runner/case_runner.h"
#include "conformance/runner/corpus_index.h"
#include "conformance/runner/supervised_run.h"
#include "core/select/gl12.h"
#include "core/support/internal_error.h"

namespace mpshade::conformance::mutation {

namespace {

constexpr long unmutated = -1;  // the mutant index of the unmutated run

// A work item's id carries the mutant it runs: "INDEX@TEST_ID" (the worker reads it back).
std::string item_id(long mutant, const std::string& test_id) { return std::to_string(mutant) + "@" + test_id; }
std::pair<long, std::string> parse_item_id(const std::string& id) {
  const std::size_t at = id.find('@');
  MPSHADE_ASSERT(at != std::string::npos, "a mutation work item without its mutant: " + id);
  return {std::strtol(id.substr(0, at).c_str(), nullptr, 10), id.substr(at + 1)};
}

// FNV-1a over the image's size and its binary32 channels: equal images, equal digests.
std::string image_digest(const image::Image& image) {
  std::uint64_t hash = 1469598103934665603ull;
  const auto mix = [&](const void* data, std::size_t bytes) {
    const auto* byte = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < bytes; ++i) hash = (hash ^ byte[i]) * 1099511628211ull;
  };
  const int size[2] = {image.width(), image.height()};
  mix(size, sizeof size);
  mix(image.channel_data(), image.pixel_count() * 4 * sizeof(float));
  char text[20];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

// What a worker tells the parent beside the case result, one JSON line per case in its own file of the side
// folder: the GL image's digest and (in the unmutated run) the points the case exercised.
struct SideRecord {
  std::string digest;  // empty when nothing was rendered
  std::vector<std::string> exercised;
};
using SideRecords = std::map<std::string, SideRecord>;  // by "ITEM/PRECISION"

CaseFunctionFactory worker_factory(std::shared_ptr<const std::vector<Mutant>> mutants, std::string side_folder) {
  return [mutants, side_folder]() -> CaseFunction {
    auto digest = std::make_shared<std::string>();
    auto exercised = std::make_shared<std::set<std::string>>();
    FaultInjection observe;
    observe.observe_gl_image = [digest](const image::Image& image) { *digest = image_digest(image); };
    const CaseFunction run_case = case_runner_factory({}, observe)();
    auto installed = std::make_shared<long>(-2);
    auto side = std::make_shared<std::ofstream>(side_folder + "/worker-" + std::to_string(::getpid()) + ".jsonl",
                                                std::ios::app);
    return [=](const WorkItem& item, const CaseConfiguration& configuration) {
      const auto [mutant, test_id] = parse_item_id(item.id);
      if (mutant != *installed) {
        if (mutant == unmutated)
          Hooks::record(exercised.get());
        else
          Hooks::install(mutants->at(static_cast<std::size_t>(mutant)));
        *installed = mutant;
      }
      exercised->clear();
      digest->clear();
      CaseResult result = run_case(WorkItem{item.path, test_id, item.configurations}, configuration);
      nlohmann::json line = {{"case", item.id + "/" + std::string(precision_name(configuration.precision))},
                             {"digest", *digest},
                             {"exercised", std::vector<std::string>(exercised->begin(), exercised->end())}};
      *side << line.dump() << "\n" << std::flush;
      return result;
    };
  };
}

SideRecords collect_side_records(const std::filesystem::path& folder) {
  SideRecords records;
  for (const auto& file : std::filesystem::directory_iterator(folder)) {
    std::ifstream in(file.path());
    std::string line;
    while (std::getline(in, line)) {
      const nlohmann::json record = nlohmann::json::parse(line, nullptr, false);
      if (record.is_discarded()) continue;  // a worker killed while writing its line
      records[record.at("case").get<std::string>()] = {record.at("digest").get<std::string>(),
                                                       record.at("exercised").get<std::vector<std::string>>()};
    }
    in.close();
    std::filesystem::remove(file.path());
  }
  return records;
}

std::vector<Oracle> failing_oracles(const CaseResult& result) {
  return result.evaluation ? result.evaluation->disagreeing : std::vector<Oracle>{};
}

// A case of the unmutated run.
struct UnmutatedCase {
  std::string test_id, category;
  Precision precision = Precision::fp32;
  bool good = false;
  CaseStatus status = CaseStatus::pass;
  std::string digest;
  double max_abs = 0;
  std::vector<Oracle> disagreeing;  // oracles failing unmutated (a declared divergence's (a) may)
};

double max_abs_of(const CaseResult& result) {
  if (!result.evaluation) return 0;
  auto found = result.evaluation->metrics.find(testfile::Metric::max_abs);
  return found == result.evaluation->metrics.end() ? 0 : found->second;
}

double ratio(const std::optional<OracleCheck>& check) {
  if (!check) return 0;
  return check->bound > 0 ? check->error / check->bound : (check->error > 0 ? 1e300 : 0);
}

// Runs items (each id INDEX@TEST_ID) in supervised workers; the results paired with their cases' side records.
struct RanCase {
  long mutant;
  std::string test_id;
  CaseResult result;
  SideRecord side;
};
std::variant<std::vector<RanCase>, std::string> run_items(const std::vector<WorkItem>& items,
                                                          const std::shared_ptr<const std::vector<Mutant>>& mutants,
                                                          const MutationRunOptions& options) {
  char folder_template[] = "/tmp/mpshade-mutation-XXXXXX";
  if (::mkdtemp(folder_template) == nullptr) return std::string("cannot make a temporary folder in /tmp");
  const std::filesystem::path folder = folder_template;
  SupervisorOptions supervisor;
  supervisor.jobs = options.jobs;
  supervisor.timeout_seconds = options.timeout_seconds;
  supervisor.memory_limit_bytes = options.memory_limit_bytes;
  auto outcome = run_supervised(items, worker_factory(mutants, folder.string()), supervisor);
  SideRecords side = collect_side_records(folder);
  std::filesystem::remove_all(folder);
  if (const auto* failure = std::get_if<std::string>(&outcome)) return *failure;
  const std::vector<CaseResult>& results = std::get<std::vector<CaseResult>>(outcome);
  std::vector<RanCase> ran;
  std::size_t next = 0;
  for (const WorkItem& item : items) {
    const auto [mutant, test_id] = parse_item_id(item.id);
    for (const CaseConfiguration& configuration : item.configurations) {
      MPSHADE_ASSERT(next < results.size(), "fewer results than cases");
      const std::string key = item.id + "/" + std::string(precision_name(configuration.precision));
      auto found = side.find(key);
      ran.push_back({mutant, test_id, results[next++], found == side.end() ? SideRecord{} : found->second});
    }
  }
  return ran;
}

}  // namespace

bool MutantResult::changed_at(Precision precision) const {
  for (const auto& [where, cell] : cells)
    if (where.first == precision && cell.changed) return true;
  return false;
}
bool MutantResult::killed_at(Precision precision) const {
  for (const auto& [where, cell] : cells)
    if (where.first == precision && cell.killed) return true;
  return false;
}
bool MutantResult::exercised_at(Precision precision) const {
  for (const auto& [where, cell] : cells)
    if (where.first == precision) return true;
  return false;
}

std::variant<MutationReport, std::string> run_mutation(const MutationRunOptions& options) {
  const auto say = [&](const std::string& line) {
    if (options.progress) options.progress(line);
  };
  std::regex case_filter, mutant_filter;
  try {
    case_filter = std::regex(options.filter.empty() ? ".*" : options.filter, std::regex::ECMAScript);
    mutant_filter = std::regex(options.mutant_filter.empty() ? ".*" : options.mutant_filter, std::regex::ECMAScript);
  } catch (const std::regex_error& error) {
    return std::string("--filter or --mutants is not an ECMAScript regular expression (") + error.what() + ")";
  }
  const CorpusListing listing = list_corpus(options.corpus);
  if (!listing.errors.empty()) return listing.errors.front();

  MutationReport report;
  report.corpus = options.corpus;
  report.cases_per_cell = options.cases_per_cell;
  report.equivalence_cases = std::max(options.cases_per_cell, options.equivalence_cases);

  // ---- the unmutated run: images and coverage ----
  std::map<std::string, std::string> path_of;
  std::vector<WorkItem> items;
  std::set<std::string> categories;
  for (const CorpusEntry& entry : listing.entries) {
    WorkItem item{entry.path, item_id(unmutated, entry.id), {}};
    for (Precision precision : all_precisions)
      if (std::regex_search(entry.id + "/" + std::string(precision_name(precision)), case_filter))
        item.configurations.emplace_back(precision);
    if (item.configurations.empty()) continue;
    path_of[entry.id] = entry.path;
    categories.insert(category_of(entry.id));
    items.push_back(std::move(item));
  }
  if (items.empty()) return std::string("--filter '" + options.filter + "' selects no case of " + options.corpus);
  report.categories.assign(categories.begin(), categories.end());
  auto no_mutants = std::make_shared<const std::vector<Mutant>>();
  say("unmutated run: " + std::to_string(items.size()) + " tests");
  auto start = std::chrono::steady_clock::now();
  auto unmutated_run = run_items(items, no_mutants, options);
  if (const auto* failure = std::get_if<std::string>(&unmutated_run)) return *failure;
  report.unmutated_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::vector<UnmutatedCase> cases;
  std::map<std::pair<std::string, Precision>, std::size_t> case_index;
  std::map<std::string, std::vector<std::size_t>> cases_of_point;  // point key → cases (corpus order)
  for (const RanCase& ran : std::get<std::vector<RanCase>>(unmutated_run)) {
    UnmutatedCase record{ran.test_id,
                         category_of(ran.test_id),
                         ran.result.precision,
                         case_status_is_good(ran.result.status) && !ran.side.digest.empty(),
                         ran.result.status,
                         ran.side.digest,
                         max_abs_of(ran.result),
                         failing_oracles(ran.result)};
    ++report.unmutated_cases;
    if (!record.good) {
      ++report.unmutated_bad;
      continue;
    }
    case_index[{record.test_id, record.precision}] = cases.size();
    for (const std::string& key : ran.side.exercised) cases_of_point[key].push_back(cases.size());
    cases.push_back(std::move(record));
  }

  // ---- the mutants: every rule-table swap, and every alternative at every point the corpus reached ----
  std::map<std::string, Point> points;
  for (const Point& point : rule_table_points(select::gl12_rule_table(Precision::fp32, select::CostModel::passes)))
    points.emplace(point.key(), point);
  for (const auto& [key, exercising] : cases_of_point) {
    std::optional<Point> point = parse_point(key);
    MPSHADE_ASSERT(point.has_value(), "an unreadable mutation point from a worker: " + key);
    points.emplace(key, *point);
  }
  auto mutants = std::make_shared<std::vector<Mutant>>();
  for (const auto& [key, point] : points)
    for (double to : alternatives(point)) {
      Mutant mutant{point, to};
      if (std::regex_search(mutant.name(), mutant_filter)) mutants->push_back(std::move(mutant));
    }
  say(std::to_string(mutants->size()) + " mutants from " + std::to_string(points.size()) + " points");

  // Each mutant's cells with the cases that exercise it there, and the cases it will run in each: at most
  // cases_per_cell, spread over the cell.
  using CellCases = std::map<std::pair<Precision, std::string>, std::vector<std::size_t>>;
  std::vector<CellCases> exercising(mutants->size()), planned(mutants->size());
  const auto spread = [](const std::vector<std::size_t>& list, int wanted) {
    const std::size_t take = std::min(list.size(), static_cast<std::size_t>(std::max(1, wanted)));
    std::vector<std::size_t> chosen;
    for (std::size_t i = 0; i < take; ++i) chosen.push_back(list[i * list.size() / take]);
    return chosen;
  };
  for (std::size_t m = 0; m < mutants->size(); ++m) {
    MutantResult result{(*mutants)[m], {}};
    auto found = cases_of_point.find(result.mutant.point.key());
    if (found != cases_of_point.end())
      for (std::size_t c : found->second) exercising[m][{cases[c].precision, cases[c].category}].push_back(c);
    for (const auto& [where, list] : exercising[m]) {
      result.cells[where].exercising = static_cast<int>(list.size());
      planned[m][where] = spread(list, options.cases_per_cell);
    }
    report.mutants.push_back(std::move(result));
  }

  // ---- rounds: the r-th planned case of every cell not yet killed ----
  // Runs (mutant, case) pairs, one work item per test and mutant, and folds each result into its cell.
  const std::shared_ptr<const std::vector<Mutant>> installed = mutants;
  std::vector<std::set<std::size_t>> ran_cases(mutants->size());
  const auto run_batch = [&](const std::vector<std::pair<std::size_t, std::size_t>>& batch,
                             const std::string& label) -> std::optional<std::string> {
    std::map<std::pair<std::string, long>, std::set<Precision>> wanted;  // (test, mutant) → precisions
    for (const auto& [m, c] : batch) {
      wanted[{cases[c].test_id, static_cast<long>(m)}].insert(cases[c].precision);
      ran_cases[m].insert(c);
    }
    std::vector<WorkItem> batch_items;
    for (const auto& [key, precisions] : wanted) {
      WorkItem item{path_of.at(key.first), item_id(key.second, key.first), {}};
      for (Precision precision : precisions) item.configurations.emplace_back(precision);
      batch_items.push_back(std::move(item));
    }
    say(label + ": " + std::to_string(batch.size()) + " cases");
    auto ran = run_items(batch_items, installed, options);
    if (const auto* failure = std::get_if<std::string>(&ran)) return *failure;
    for (const RanCase& one : std::get<std::vector<RanCase>>(ran)) {
      ++report.mutant_cases;
      MutantResult& mutant = report.mutants[static_cast<std::size_t>(one.mutant)];
      const Precision precision = one.result.precision;
      const UnmutatedCase& before = cases[case_index.at({one.test_id, precision})];
      Cell& cell = mutant.cells[{precision, before.category}];
      ++cell.run;
      // The oracles the mutant made fail: those already failing unmutated (a declared divergence's (a)) say nothing.
      std::vector<Oracle> newly_failing;
      for (Oracle oracle : failing_oracles(one.result))
        if (std::find(before.disagreeing.begin(), before.disagreeing.end(), oracle) == before.disagreeing.end())
          newly_failing.push_back(oracle);
      CaseOutcomeRecord outcome{one.test_id,
                                one.result.status,
                                before.status,
                                one.side.digest.empty() || one.side.digest != before.digest,
                                newly_failing,
                                one.result.evaluation ? ratio(one.result.evaluation->compiler) : 0,
                                one.result.evaluation ? ratio(one.result.evaluation->executor) : 0,
                                max_abs_of(one.result),
                                before.max_abs};
      cell.changed = cell.changed || outcome.image_changed;
      if (!case_status_is_good(one.result.status)) {
        cell.killed = true;
        cell.kill = outcome;
      } else if (outcome.image_changed && !cell.survivor) {
        cell.survivor = outcome;
      }
    }
    return std::nullopt;
  };

  start = std::chrono::steady_clock::now();
  for (int round = 0; round < std::max(1, options.cases_per_cell); ++round) {
    std::vector<std::pair<std::size_t, std::size_t>> batch;
    for (std::size_t m = 0; m < mutants->size(); ++m)
      for (const auto& [where, chosen] : planned[m])
        if (static_cast<std::size_t>(round) < chosen.size() && !report.mutants[m].cells[where].killed)
          batch.emplace_back(m, chosen[static_cast<std::size_t>(round)]);
    if (batch.empty()) break;
    if (auto failure = run_batch(batch, "round " + std::to_string(round + 1))) return *failure;
  }

  // ---- widening: a mutant that changed nothing runs up to equivalence_cases per cell before it is equivalent ----
  {
    std::vector<std::pair<std::size_t, std::size_t>> batch;
    for (std::size_t m = 0; m < mutants->size(); ++m) {
      bool seen = false;
      for (const auto& [where, cell] : report.mutants[m].cells) seen = seen || cell.changed || cell.killed;
      if (seen) continue;
      for (const auto& [where, list] : exercising[m])
        for (std::size_t c : spread(list, options.equivalence_cases))
          if (!ran_cases[m].count(c)) batch.emplace_back(m, c);
    }
    report.widening_cases = static_cast<int>(batch.size());
    if (!batch.empty())
      if (auto failure = run_batch(batch, "widening the equivalent")) return *failure;
  }

  // ---- confirmation: a survivor at P runs every other case of P that exercises it, until one kills it ----
  const auto survives = [&](std::size_t m, Precision precision) {
    return report.mutants[m].changed_at(precision) && !report.mutants[m].killed_at(precision);
  };
  for (std::size_t chunk : {std::size_t{16}, std::size_t{64}, std::size_t{256}, cases.size()}) {
    std::vector<std::pair<std::size_t, std::size_t>> batch;
    for (std::size_t m = 0; m < mutants->size(); ++m)
      for (Precision precision : all_precisions) {
        if (!survives(m, precision)) continue;
        std::size_t taken = 0;
        for (std::size_t c : cases_of_point[report.mutants[m].mutant.point.key()])
          if (cases[c].precision == precision && !ran_cases[m].count(c) && taken < chunk) {
            batch.emplace_back(m, c);
            ++taken;
          }
      }
    if (batch.empty()) break;
    report.confirmation_cases += static_cast<int>(batch.size());
    if (auto failure = run_batch(batch, "confirming survivors")) return *failure;
  }
  report.mutant_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

// ---- the kill table ----

namespace {

struct PrecisionSummary {
  int exercised = 0, changed = 0, killed = 0, equivalent = 0, killed_unchanged = 0;
  std::map<std::string, int> by_oracle;  // "compiler", "executor", "precision", "error or crash"
};

std::vector<std::string> kill_causes(const MutantResult& mutant, Precision precision) {
  std::set<std::string> causes;
  for (const auto& [where, cell] : mutant.cells) {
    if (where.first != precision || !cell.kill) continue;
    if (cell.kill->status != CaseStatus::fail) causes.insert("error or crash");
    for (Oracle oracle : cell.kill->disagreeing) causes.insert(std::string(oracle_name(oracle)));
  }
  return {causes.begin(), causes.end()};
}

bool rule_site(const MutantResult& mutant) { return mutant.mutant.point.site != Site::executor_state; }

PrecisionSummary summarise(const MutationReport& report, Precision precision, const std::optional<bool>& rule_sites) {
  PrecisionSummary summary;
  for (const MutantResult& mutant : report.mutants) {
    if (!mutant.exercised_at(precision)) continue;
    if (rule_sites && rule_site(mutant) != *rule_sites) continue;
    ++summary.exercised;
    const bool changed = mutant.changed_at(precision), killed = mutant.killed_at(precision);
    if (changed) ++summary.changed;
    if (changed && killed) {
      ++summary.killed;
      for (const std::string& cause : kill_causes(mutant, precision)) ++summary.by_oracle[cause];
    }
    if (!changed && !killed) ++summary.equivalent;
    if (!changed && killed) ++summary.killed_unchanged;
  }
  return summary;
}

std::string percent(int part, int whole) {
  if (whole == 0) return "–";
  char text[16];
  std::snprintf(text, sizeof text, "%.1f %%", 100.0 * part / whole);
  return text;
}

std::string fixed(double value, const char* format = "%.3g") {
  char text[32];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

}  // namespace

double lowest_score(const MutationReport& report) {
  double lowest = 1;
  for (Precision precision : all_precisions) {
    const PrecisionSummary summary = summarise(report, precision, std::nullopt);
    if (summary.changed > 0) lowest = std::min(lowest, static_cast<double>(summary.killed) / summary.changed);
  }
  return lowest;
}

std::string kill_table_markdown(const MutationReport& report) {
  int by_site[3] = {0, 0, 0}, exercised = 0, equivalent = 0, changed_somewhere = 0;
  for (const MutantResult& mutant : report.mutants) {
    ++by_site[static_cast<int>(mutant.mutant.point.site)];
    if (!mutant.exercised()) continue;
    ++exercised;
    bool changed = false, killed = false;
    for (Precision precision : all_precisions)
      changed = changed || mutant.changed_at(precision), killed = killed || mutant.killed_at(precision);
    if (changed) ++changed_somewhere;
    if (!changed && !killed) ++equivalent;
  }
  std::string text;
  text += "Mutants generated: " + std::to_string(report.mutants.size()) + " (rule table " + std::to_string(by_site[0]) +
          ", emitted pass " + std::to_string(by_site[1]) + ", executor state " + std::to_string(by_site[2]) +
          "); exercised by some case: " + std::to_string(exercised) +
          "; output-changing at some precision: " + std::to_string(changed_somewhere) +
          "; equivalent (no image changed, nothing failed): " + std::to_string(equivalent) + ".\n";
  text +=
      "Unmutated run: " + std::to_string(report.unmutated_cases) + " cases (" + std::to_string(report.unmutated_bad) +
      " not passing, not used) in " + fixed(report.unmutated_seconds, "%.0f") +
      " s; mutants: " + std::to_string(report.mutant_cases) + " cases in " + fixed(report.mutant_seconds, "%.0f") +
      " s, at most " + std::to_string(report.cases_per_cell) + " per mutant, precision and category, then " +
      std::to_string(report.confirmation_cases) +
      " more confirming survivors (every case of the precision that exercises them); an unchanged mutant ran up to " +
      std::to_string(report.equivalence_cases) + " per cell (" + std::to_string(report.widening_cases) +
      " cases) before it counts as equivalent.\n\n";

  text +=
      "| precision | exercised | output-changing | killed | score | equivalent | survived | killed, image unchanged "
      "|\n";
  text += "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (Precision precision : all_precisions) {
    const PrecisionSummary s = summarise(report, precision, std::nullopt);
    text += "| " + std::string(precision_name(precision)) + " | " + std::to_string(s.exercised) + " | " +
            std::to_string(s.changed) + " | " + std::to_string(s.killed) + " | " + percent(s.killed, s.changed) +
            " | " + std::to_string(s.equivalent) + " | " + std::to_string(s.changed - s.killed) + " | " +
            std::to_string(s.killed_unchanged) + " |\n";
  }

  text += "\nKills per oracle (a killed mutant counts under every oracle that failed in its killing cases):\n\n";
  text +=
      "| precision | mutants of | output-changing | killed | score | (a) compiler | (b) executor | (c) precision | "
      "error or crash |\n";
  text += "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (Precision precision : all_precisions)
    for (bool rules : {true, false}) {
      const PrecisionSummary s = summarise(report, precision, rules);
      const auto count = [&](const char* cause) {
        auto found = s.by_oracle.find(cause);
        return std::to_string(found == s.by_oracle.end() ? 0 : found->second);
      };
      text += "| " + std::string(precision_name(precision)) + " | " +
              (rules ? "the rule table (rule table, emitted pass)" : "the executor's GL state") + " | " +
              std::to_string(s.changed) + " | " + std::to_string(s.killed) + " | " + percent(s.killed, s.changed) +
              " | " + count("compiler") + " | " + count("executor") + " | " + count("precision") + " | " +
              count("error or crash") + " |\n";
    }

  text += "\nPer category: killed / output-changing mutants in the category's cases.\n\n| category |";
  for (Precision precision : all_precisions) text += " " + std::string(precision_name(precision)) + " |";
  text += "\n| --- |";
  for (std::size_t i = 0; i < all_precisions.size(); ++i) text += " ---: |";
  text += "\n";
  for (const std::string& category : report.categories) {
    text += "| " + category + " |";
    for (Precision precision : all_precisions) {
      int changed = 0, killed = 0;
      for (const MutantResult& mutant : report.mutants) {
        auto found = mutant.cells.find({precision, category});
        if (found == mutant.cells.end() || !found->second.changed) continue;
        ++changed;
        if (found->second.killed) ++killed;
      }
      text += " " + std::to_string(killed) + " / " + std::to_string(changed) + " |";
    }
    text += "\n";
  }

  text +=
      "\nSurvivors (output-changing at a precision, no case failed there), with the first case whose image "
      "changed:\n\n";
  int survivors = 0;
  for (const MutantResult& mutant : report.mutants)
    for (Precision precision : all_precisions) {
      if (!mutant.changed_at(precision) || mutant.killed_at(precision)) continue;
      ++survivors;
      text += "- `" + mutant.mutant.name() + "` at " + std::string(precision_name(precision)) + ":";
      for (const auto& [where, cell] : mutant.cells) {
        if (where.first != precision || !cell.survivor) continue;
        const CaseOutcomeRecord& shown = *cell.survivor;
        text += " " + shown.test_id +
                (shown.unmutated_status == CaseStatus::expected_divergence ? " (a declared divergence: " : " (") +
                "max-abs " + fixed(shown.unmutated_max_abs) + " → " + fixed(shown.max_abs) + ", (a) " +
                fixed(shown.compiler_ratio) + " and (b) " + fixed(shown.executor_ratio) + " of their bounds);";
      }
      text += "\n";
    }
  if (survivors == 0) text += "none\n";

  text += "\nEquivalent mutants (no image changed in the cases they ran, nothing failed):\n\n";
  for (const MutantResult& mutant : report.mutants) {
    if (!mutant.exercised()) continue;
    bool seen = false;
    int ran = 0;
    for (const auto& [where, cell] : mutant.cells) seen = seen || cell.changed || cell.killed, ran += cell.run;
    if (!seen) text += "- `" + mutant.mutant.name() + "` (" + std::to_string(ran) + " cases)\n";
  }
  text += "\nKilled though no image changed (the simulator's exact run, not GL's image, moved):\n\n";
  for (const MutantResult& mutant : report.mutants)
    for (Precision precision : all_precisions)
      if (mutant.killed_at(precision) && !mutant.changed_at(precision))
        text += "- `" + mutant.mutant.name() + "` at " + std::string(precision_name(precision)) + "\n";
  return text;
}

nlohmann::json kill_table_json(const MutationReport& report) {
  const auto outcome_json = [](const CaseOutcomeRecord& outcome) {
    nlohmann::json oracles = nlohmann::json::array();
    for (Oracle oracle : outcome.disagreeing) oracles.push_back(oracle_name(oracle));
    return nlohmann::json{{"test", outcome.test_id},
                          {"status", case_status_name(outcome.status)},
                          {"unmutated_status", case_status_name(outcome.unmutated_status)},
                          {"image_changed", outcome.image_changed},
                          {"disagreeing", oracles},
                          {"compiler_fraction_of_bound", outcome.compiler_ratio},
                          {"executor_fraction_of_bound", outcome.executor_ratio},
                          {"max_abs", outcome.max_abs},
                          {"unmutated_max_abs", outcome.unmutated_max_abs}};
  };
  nlohmann::json mutants = nlohmann::json::array();
  for (const MutantResult& mutant : report.mutants) {
    nlohmann::json cells = nlohmann::json::array();
    for (const auto& [where, cell] : mutant.cells) {
      nlohmann::json entry = {{"precision", precision_name(where.first)},
                              {"category", where.second},
                              {"exercising", cell.exercising},
                              {"run", cell.run},
                              {"changed", cell.changed},
                              {"killed", cell.killed}};
      if (cell.kill) entry["kill"] = outcome_json(*cell.kill);
      if (cell.survivor) entry["survivor"] = outcome_json(*cell.survivor);
      cells.push_back(entry);
    }
    mutants.push_back({{"name", mutant.mutant.name()},
                       {"site", site_name(mutant.mutant.point.site)},
                       {"point", mutant.mutant.point.key()},
                       {"to", mutant.mutant.to},
                       {"cells", cells}});
  }
  nlohmann::json precisions = nlohmann::json::object();
  for (Precision precision : all_precisions) {
    const PrecisionSummary s = summarise(report, precision, std::nullopt);
    precisions[std::string(precision_name(precision))] = {{"exercised", s.exercised},
                                                          {"output_changing", s.changed},
                                                          {"killed", s.killed},
                                                          {"score", s.changed > 0 ? double(s.killed) / s.changed : 1.0},
                                                          {"equivalent", s.equivalent},
                                                          {"survived", s.changed - s.killed},
                                                          {"killed_image_unchanged", s.killed_unchanged},
                                                          {"kills_by_oracle", s.by_oracle}};
  }
  return {{"corpus", report.corpus},
          {"cases_per_cell", report.cases_per_cell},
          {"unmutated_cases", report.unmutated_cases},
          {"unmutated_not_passing", report.unmutated_bad},
          {"mutant_cases", report.mutant_cases},
          {"confirmation_cases", report.confirmation_cases},
          {"equivalence_cases", report.equivalence_cases},
          {"widening_cases", report.widening_cases},
          {"unmutated_seconds", report.unmutated_seconds},
          {"mutant_seconds", report.mutant_seconds},
          {"precisions", precisions},
          {"mutants", mutants}};
}

}  // namespace mpshade::conformance::mutation
