// The mutation-score run: one unmutated run of the corpus that records, per case, its GL image and the mutation
// points it exercises (mutation.h); the mutants generated from those points and from the rule table; then each
// mutant on the cases that exercise its point, a few per (precision, category) cell and stopping a cell at its
// first kill; a mutant that changed nothing then on more of its cases (up to equivalence_cases per cell); then each
// survivor at a precision on every other case of that precision that exercises it, until one kills it; and the
// kill table per precision and category. Cases run in the conformance runner's supervised
// workers (conformance/runner/supervised_run.h) through its CaseRunner, judged by the three oracles.
//
// A mutant is killed at precision P when some case at P fails (any oracle, or an error or crash). It changes the
// output at P when its GL image differs from the unmutated run's in some case it ran at P; a mutant that changes
// no image it ran is equivalent (counted apart, not as a survivor). The score at P: killed mutants among those
// that change the output at P.
#pragma once

#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "conformance/mutation/mutation.h"
#include "conformance/runner/case_evaluation.h"
#include "core/support/precision.h"

namespace mpshade::conformance::mutation {

struct MutationRunOptions {
  std::string corpus = "corpus";
  std::string filter;                // ECMAScript regex over "ID/PRECISION" (as mpshade conform); empty: every case
  std::string mutant_filter;         // ECMAScript regex over mutant names; empty: every mutant
  int cases_per_cell = 4;            // cases a mutant runs per (precision, category) at most, spread over the corpus
  int equivalence_cases = 16;        // cases per cell a mutant that changed nothing runs before it counts as equivalent
  int jobs = 1;                      // worker processes
  double timeout_seconds = 120;      // per case
  long long memory_limit_bytes = 0;  // per worker (0: none)
  std::function<void(const std::string& line)> progress;  // one line per phase and round
};

// A case a mutant ran and how it came out.
struct CaseOutcomeRecord {
  std::string test_id;
  CaseStatus status = CaseStatus::pass;
  CaseStatus unmutated_status = CaseStatus::pass;  // pass, or expected-divergence for a declared divergence
  bool image_changed = false;
  std::vector<Oracle> disagreeing;                // the oracles that fail mutated and did not unmutated
  double compiler_ratio = 0, executor_ratio = 0;  // (a) and (b) as fractions of their bounds (0 when absent)
  double max_abs = 0, unmutated_max_abs = 0;      // (c)'s max |GL − reference|, mutated and unmutated
};

// One mutant in one (precision, category) cell.
struct Cell {
  int exercising = 0;  // cases of the cell whose unmutated run reaches the mutant's point
  int run = 0;         // of them, how many the mutant ran
  bool changed = false, killed = false;
  std::optional<CaseOutcomeRecord> kill;      // the killing case
  std::optional<CaseOutcomeRecord> survivor;  // the first case that changed its image and passed
};

struct MutantResult {
  Mutant mutant;
  std::map<std::pair<Precision, std::string>, Cell> cells;  // (precision, category) → cell; only exercised ones
  bool exercised() const { return !cells.empty(); }
  bool changed_at(Precision precision) const;
  bool killed_at(Precision precision) const;
  bool exercised_at(Precision precision) const;
};

struct MutationReport {
  std::string corpus;
  int cases_per_cell = 0;
  int unmutated_cases = 0;     // cases of the unmutated run
  int unmutated_bad = 0;       // of them, not passing: no mutant runs them (they cannot be killed)
  int mutant_cases = 0;        // cases the mutants ran
  int equivalence_cases = 0;   // MutationRunOptions::equivalence_cases
  int widening_cases = 0;      // of the mutant cases, run to widen the apparently equivalent
  int confirmation_cases = 0;  // of them, run to confirm survivors (every exercising case of the precision)
  double unmutated_seconds = 0, mutant_seconds = 0;
  std::vector<std::string> categories;
  std::vector<MutantResult> mutants;  // every generated mutant, the unexercised ones with no cells
};

std::variant<MutationReport, std::string> run_mutation(const MutationRunOptions& options);

// The kill table (markdown): per precision the score, per category × precision killed / output-changing, kills
// per oracle and site, then every surviving mutant with the case that shows it.
std::string kill_table_markdown(const MutationReport& report);
nlohmann::json kill_table_json(const MutationReport& report);
// The lowest score over the precisions that have an output-changing mutant (1 when none has).
double lowest_score(const MutationReport& report);

}  // namespace mpshade::conformance::mutation
