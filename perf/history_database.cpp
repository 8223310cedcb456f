// The SQLite perf history (see history_database.h and perf/README.md, "History database").
#include "perf/history_database.h"

#include <sqlite3.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <set>
#include <tuple>

namespace mpshade::perf {

namespace {

// Version 1 of the schema. Every change adds a version and a migration from the one before.
constexpr const char* schema_v1 = R"sql(
CREATE TABLE schema_version (version INTEGER NOT NULL);
CREATE TABLE runs (
  id INTEGER PRIMARY KEY,
  commit_id TEXT NOT NULL,
  date TEXT NOT NULL,
  machine TEXT NOT NULL,
  build_configuration TEXT NOT NULL
);
CREATE TABLE inputs (
  id INTEGER PRIMARY KEY,
  run_id INTEGER NOT NULL REFERENCES runs(id),
  path TEXT NOT NULL,
  kind TEXT NOT NULL,
  context TEXT NOT NULL
);
CREATE TABLE samples (
  input_id INTEGER NOT NULL REFERENCES inputs(id),
  benchmark TEXT NOT NULL,
  metric TEXT NOT NULL,
  repetition INTEGER NOT NULL,
  value REAL NOT NULL
);
CREATE INDEX samples_by_input ON samples(input_id);
CREATE TABLE pass_counts (
  input_id INTEGER NOT NULL REFERENCES inputs(id),
  test TEXT NOT NULL,
  target TEXT NOT NULL,
  precision TEXT NOT NULL,
  passes INTEGER NOT NULL
);
CREATE INDEX pass_counts_by_input ON pass_counts(input_id);
INSERT INTO schema_version (version) VALUES (1);
)sql";

// How long a writer waits for another's transaction before giving up.
constexpr int busy_timeout_milliseconds = 60000;

class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql, const std::string& path) : db_(db), path_(path) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &statement_, nullptr) != SQLITE_OK) fail("preparing a statement");
  }
  ~Statement() { sqlite3_finalize(statement_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int index, const std::string& text) {
    sqlite3_bind_text(statement_, index, text.c_str(), static_cast<int>(text.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Statement& bind(int index, long long value) {
    sqlite3_bind_int64(statement_, index, value);
    return *this;
  }
  Statement& bind(int index, double value) {
    sqlite3_bind_double(statement_, index, value);
    return *this;
  }
  // True while there is a row to read.
  bool step() {
    int status = sqlite3_step(statement_);
    if (status == SQLITE_ROW) return true;
    if (status == SQLITE_DONE) return false;
    fail("running a statement");
  }
  void run_once() {
    step();
    sqlite3_reset(statement_);
    sqlite3_clear_bindings(statement_);
  }
  std::string text(int column) const {
    const unsigned char* value = sqlite3_column_text(statement_, column);
    return value ? reinterpret_cast<const char*>(value) : "";
  }
  long long integer(int column) const { return sqlite3_column_int64(statement_, column); }
  double real(int column) const { return sqlite3_column_double(statement_, column); }

 private:
  [[noreturn]] void fail(const char* doing) const {
    throw HistoryError(path_ + ": " + doing + " failed: " + sqlite3_errmsg(db_));
  }
  sqlite3* db_;
  std::string path_;
  sqlite3_stmt* statement_ = nullptr;
};

bool has_table(sqlite3* db, const std::string& path, const char* name) {
  Statement query(db, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = ?", path);
  query.bind(1, std::string(name));
  query.step();
  return query.integer(0) > 0;
}

}  // namespace

std::string utc_now() {
  std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm parts{};
  ::gmtime_r(&now, &parts);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &parts);
  return text;
}

std::string default_history_path(const std::string& option) {
  if (!option.empty()) return option;
  if (const char* environment = std::getenv("MPSHADE_PERF_DB"); environment && *environment) return environment;
  return "build/perf/history.sqlite";
}

HistoryDatabase::HistoryDatabase(const std::string& path, Mode mode) : path_(path) {
  std::error_code ignored;
  if (mode == Mode::read_only && !std::filesystem::exists(path, ignored))
    throw HistoryError(path + ": no perf history there (record a run first: mpshade perf record)");
  if (mode == Mode::read_write) {
    std::filesystem::path folder = std::filesystem::path(path).parent_path();
    if (!folder.empty()) std::filesystem::create_directories(folder, ignored);
  }
  int flags = mode == Mode::read_only ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw HistoryError(path + ": cannot open the perf history: " + message);
  }
  sqlite3_busy_timeout(db_, busy_timeout_milliseconds);
  try {
    if (mode == Mode::read_write) {
      // WAL lets readers (check, dashboard) run beside a writer; the journal mode is a property of the file.
      execute("PRAGMA journal_mode = WAL");
      execute("BEGIN IMMEDIATE");
      try {
        if (!has_table(db_, path_, "schema_version")) {
          if (has_table(db_, path_, "runs"))
            throw HistoryError(path + ": has tables but no schema_version: not a perf history of mpshade");
          execute(schema_v1);
        }
        execute("COMMIT");
      } catch (...) {
        sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
        throw;
      }
    }
    if (!has_table(db_, path_, "schema_version"))
      throw HistoryError(path + ": not a perf history of mpshade (no schema_version table)");
    Statement version(db_, "SELECT max(version) FROM schema_version", path_);
    version.step();
    const long long found = version.integer(0);
    if (found > history_schema_version)
      throw HistoryError(path + ": perf history schema version " + std::to_string(found) +
                         " is newer than this mpshade reads (" + std::to_string(history_schema_version) +
                         "); use a newer mpshade, or another --db");
    if (found < 1) throw HistoryError(path + ": schema_version holds no valid version");
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

HistoryDatabase::~HistoryDatabase() { sqlite3_close(db_); }

void HistoryDatabase::execute(const std::string& sql) const {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    std::string text = message ? message : sqlite3_errmsg(db_);
    sqlite3_free(message);
    throw HistoryError(path_ + ": " + text);
  }
}

long long HistoryDatabase::record(RunInfo run, const std::vector<RunInput>& inputs) {
  // One pass count per test × target × precision in a run, whichever file it came from.
  std::set<std::tuple<std::string, std::string, std::string>> counted;
  for (const RunInput& input : inputs)
    for (const PassCount& count : input.pass_counts)
      if (!counted.insert({count.test, count.target, count.precision}).second)
        throw InputError(input.path + ": counts: " + count.test + " " + count.target + " " + count.precision +
                         " is counted by another file of this run too");
  execute("BEGIN IMMEDIATE");
  try {
    Statement insert_run(db_, "INSERT INTO runs (commit_id, date, machine, build_configuration) VALUES (?, ?, ?, ?)",
                         path_);
    insert_run.bind(1, run.commit).bind(2, run.date).bind(3, run.machine).bind(4, run.build_configuration);
    insert_run.run_once();
    run.id = sqlite3_last_insert_rowid(db_);
    Statement insert_input(db_, "INSERT INTO inputs (run_id, path, kind, context) VALUES (?, ?, ?, ?)", path_);
    Statement insert_sample(
        db_, "INSERT INTO samples (input_id, benchmark, metric, repetition, value) VALUES (?, ?, ?, ?, ?)", path_);
    Statement insert_count(
        db_, "INSERT INTO pass_counts (input_id, test, target, precision, passes) VALUES (?, ?, ?, ?, ?)", path_);
    for (const RunInput& input : inputs) {
      insert_input.bind(1, run.id).bind(2, input.path).bind(3, std::string(input_kind_name(input.kind)));
      insert_input.bind(4, input.context.dump());
      insert_input.run_once();
      const long long input_id = sqlite3_last_insert_rowid(db_);
      for (const Sample& sample : input.samples) {
        insert_sample.bind(1, input_id).bind(2, sample.benchmark).bind(3, sample.metric);
        insert_sample.bind(4, static_cast<long long>(sample.repetition)).bind(5, sample.value);
        insert_sample.run_once();
      }
      for (const PassCount& count : input.pass_counts) {
        insert_count.bind(1, input_id).bind(2, count.test).bind(3, count.target).bind(4, count.precision);
        insert_count.bind(5, static_cast<long long>(count.passes));
        insert_count.run_once();
      }
    }
    execute("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  return run.id;
}

std::vector<RunInfo> HistoryDatabase::runs() const {
  Statement query(db_, "SELECT id, commit_id, date, machine, build_configuration FROM runs ORDER BY id", path_);
  std::vector<RunInfo> runs;
  while (query.step()) runs.push_back({query.integer(0), query.text(1), query.text(2), query.text(3), query.text(4)});
  return runs;
}

SeriesValues HistoryDatabase::samples_of(long long run_id, const std::vector<InputKind>& kinds) const {
  Statement query(db_,
                  "SELECT s.benchmark, s.metric, s.value, i.kind FROM samples s JOIN inputs i ON s.input_id = i.id "
                  "WHERE i.run_id = ? ORDER BY i.id, s.benchmark, s.metric, s.repetition",
                  path_);
  query.bind(1, run_id);
  std::set<std::string> wanted;
  for (InputKind kind : kinds) wanted.insert(input_kind_name(kind));
  SeriesValues values;
  while (query.step())
    if (wanted.count(query.text(3))) values[{query.text(0), query.text(1)}].push_back(query.real(2));
  return values;
}

std::vector<PassCount> HistoryDatabase::pass_counts_of(long long run_id) const {
  Statement query(
      db_,
      "SELECT p.test, p.target, p.precision, p.passes FROM pass_counts p JOIN inputs i ON p.input_id = i.id "
      "WHERE i.run_id = ? ORDER BY p.test, p.target, p.precision",
      path_);
  query.bind(1, run_id);
  std::vector<PassCount> counts;
  while (query.step())
    counts.push_back({query.text(0), query.text(1), query.text(2), static_cast<int>(query.integer(3))});
  return counts;
}

std::vector<std::pair<std::string, std::string>> HistoryDatabase::inputs_of(long long run_id) const {
  Statement query(db_, "SELECT path, kind FROM inputs WHERE run_id = ? ORDER BY id", path_);
  query.bind(1, run_id);
  std::vector<std::pair<std::string, std::string>> inputs;
  while (query.step()) inputs.emplace_back(query.text(0), query.text(1));
  return inputs;
}

}  // namespace mpshade::perf
