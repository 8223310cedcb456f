// The SQLite perf history: runs read back as recorded, a failed record stores nothing, a newer schema is
// refused, and check_history picks the earlier run of the same machine and build.
#include "perf/history_database.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>

#include "perf/regression_check.h"

namespace mpshade::perf {
namespace {

class HistoryDatabaseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = std::filesystem::temp_directory_path() / ("mpshade-history-test-" + std::to_string(::getpid()));
    std::filesystem::remove_all(folder_);
    path_ = (folder_ / "sub" / "history.sqlite").string();
  }
  void TearDown() override { std::filesystem::remove_all(folder_); }

  static RunInput benchmark_input(double centre) {
    RunInput input;
    input.path = "bench.json";
    const double spread[9] = {-0.010, 0.004, -0.006, 0.008, 0.000, -0.002, 0.010, -0.008, 0.006};
    for (int i = 0; i < 9; ++i) input.samples.push_back({"fill/x", "real_time", i, centre * (1 + spread[i])});
    return input;
  }
  static RunInfo run_on(const std::string& machine) {
    return {0, "abc1234", "2026-12-16T19:00:00Z", machine, "Release"};
  }

  std::filesystem::path folder_;
  std::string path_;
};

TEST_F(HistoryDatabaseTest, RunsReadBackAsRecorded) {
  HistoryDatabase database(path_, HistoryDatabase::Mode::read_write);  // creates the folder and the schema
  RunInput counts;
  counts.path = "counts.json";
  counts.kind = InputKind::passcount;
  counts.pass_counts = {{"a/b", "gl12", "fp16", 4}};
  const long long id = database.record(run_on("dev"), {benchmark_input(10.0), counts});
  EXPECT_EQ(id, 1);
  std::vector<RunInfo> runs = database.runs();
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].machine, "dev");
  EXPECT_EQ(runs[0].build_configuration, "Release");
  SeriesValues values = database.samples_of(id, {InputKind::benchmark});
  const std::vector<double>& times = values[SeriesKey{"fill/x", "real_time"}];
  ASSERT_EQ(times.size(), 9u);
  EXPECT_DOUBLE_EQ(times[0], 10.0 * 0.99);  // repetition 0 first
  EXPECT_TRUE(database.samples_of(id, {InputKind::conform}).empty());
  ASSERT_EQ(database.pass_counts_of(id).size(), 1u);
  EXPECT_EQ(database.pass_counts_of(id)[0].passes, 4);
  EXPECT_EQ(database.inputs_of(id).size(), 2u);
}

TEST_F(HistoryDatabaseTest, AFailedRecordStoresNothing) {
  HistoryDatabase database(path_, HistoryDatabase::Mode::read_write);
  RunInput first, second;
  first.path = "one.json";
  second.path = "two.json";
  first.pass_counts = second.pass_counts = {{"a/b", "gl12", "fp16", 4}};
  EXPECT_THROW(database.record(run_on("dev"), {benchmark_input(1.0), first, second}), InputError);
  EXPECT_TRUE(database.runs().empty());
}

TEST_F(HistoryDatabaseTest, ANewerSchemaIsRefused) {
  { HistoryDatabase database(path_, HistoryDatabase::Mode::read_write); }
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(path_.c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, "UPDATE schema_version SET version = 7", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(raw);
  try {
    HistoryDatabase database(path_, HistoryDatabase::Mode::read_only);
    ADD_FAILURE() << "a newer schema was opened";
  } catch (const HistoryError& error) {
    EXPECT_NE(std::string(error.what()).find("schema version 7 is newer than this mpshade reads (1)"),
              std::string::npos)
        << error.what();
  }
}

TEST_F(HistoryDatabaseTest, MissingOrForeignFilesAreRefused) {
  EXPECT_THROW(HistoryDatabase(path_, HistoryDatabase::Mode::read_only), HistoryError);
  std::filesystem::create_directories(folder_);
  const std::string text_file = (folder_ / "notes.txt").string();
  FILE* file = std::fopen(text_file.c_str(), "w");
  std::fputs("not a database, just text that is long enough to have a header........................", file);
  std::fclose(file);
  EXPECT_THROW(HistoryDatabase(text_file, HistoryDatabase::Mode::read_write), HistoryError);
}

TEST_F(HistoryDatabaseTest, CheckComparesWithTheEarlierRunOfTheSameMachine) {
  HistoryDatabase database(path_, HistoryDatabase::Mode::read_write);
  database.record(run_on("dev"), {benchmark_input(10.0)});
  auto first = check_history(database, {}, {});
  ASSERT_TRUE(std::holds_alternative<std::string>(first));
  EXPECT_NE(std::get<std::string>(first).find("is the first on machine dev"), std::string::npos);

  database.record(run_on("other"), {benchmark_input(50.0)});  // another machine: never compared with dev
  database.record(run_on("dev"), {benchmark_input(12.0)});
  auto outcome = check_history(database, {}, {});
  ASSERT_TRUE(std::holds_alternative<CheckReport>(outcome));
  const CheckReport& report = std::get<CheckReport>(outcome);
  ASSERT_EQ(report.series.size(), 1u);
  EXPECT_EQ(report.series[0].verdict, Verdict::regression);
  EXPECT_DOUBLE_EQ(report.series[0].old_median, 10.0);
  EXPECT_NE(report.old_label.find("run 1 "), std::string::npos) << report.old_label;

  HistoryCheckOptions against;
  against.against = 2;
  EXPECT_DOUBLE_EQ(std::get<CheckReport>(check_history(database, against, {})).series[0].old_median, 50.0);
  against.against = 9;
  EXPECT_THROW(check_history(database, against, {}), HistoryError);
}

}  // namespace
}  // namespace mpshade::perf
