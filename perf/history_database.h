// The perf history: an SQLite database of runs (commit, date, machine, build configuration), the files each
// run was recorded from, every repetition of every benchmark metric, and pass counts. The schema is versioned
// (table schema_version; perf/README.md documents it); writes are transactions, and the database is in WAL mode
// with a busy timeout so that concurrent `mpshade perf record`s both land.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "perf/run_inputs.h"

struct sqlite3;

namespace mpshade::perf {

// The schema this mpshade writes and reads; a database with a newer one is refused.
inline constexpr int history_schema_version = 1;

// A database that cannot be opened, is not a perf history, has a newer schema, or failed a statement.
class HistoryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunInfo {
  long long id = 0;  // assigned by record
  std::string commit;
  std::string date;  // UTC, ISO 8601 ("2026-12-16T19:30:00Z")
  std::string machine;
  std::string build_configuration;
};

using SeriesKey = std::pair<std::string, std::string>;  // benchmark, metric
using SeriesValues = std::map<SeriesKey, std::vector<double>>;

// The current time as a run's date: UTC, ISO 8601 ("2026-12-16T19:30:00Z").
std::string utc_now();

// --db, else $MPSHADE_PERF_DB, else build/perf/history.sqlite.
std::string default_history_path(const std::string& option);

class HistoryDatabase {
 public:
  enum class Mode { read_only, read_write };
  // read_write creates the file (and its folder) and the schema when missing; read_only refuses a missing file.
  HistoryDatabase(const std::string& path, Mode mode);
  ~HistoryDatabase();
  HistoryDatabase(const HistoryDatabase&) = delete;
  HistoryDatabase& operator=(const HistoryDatabase&) = delete;

  // Stores one run made of `inputs` in one transaction; returns its id. Nothing is stored when it throws.
  long long record(RunInfo run, const std::vector<RunInput>& inputs);

  std::vector<RunInfo> runs() const;  // oldest first (by id)
  // The run's values from inputs of the given kinds (benchmark; or conform and sweep for the summaries), each
  // series in repetition order.
  SeriesValues samples_of(long long run_id, const std::vector<InputKind>& kinds) const;
  std::vector<PassCount> pass_counts_of(long long run_id) const;
  std::vector<std::pair<std::string, std::string>> inputs_of(long long run_id) const;  // path, kind

 private:
  void execute(const std::string& sql) const;
  std::string path_;
  sqlite3* db_ = nullptr;
};

}  // namespace mpshade::perf
