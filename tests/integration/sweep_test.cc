// Sweeps on the real wheelweard with its local executor: the Cartesian product of the
// parameters, one labelled job per combination, the combined result table, and clear refusals
// that store nothing.
#include <fstream>
#include <set>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/integration/process.h"

namespace wheelwear::testing {
namespace {

using ::testing::HasSubstr;
using json = nlohmann::json;

class SweepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    daemon_ = std::make_unique<DaemonProcess>(WHEELWEARD_BINARY, dir_.path() / "data",
                                              std::vector<std::string>{"--workers", "2"});
    ASSERT_TRUE(daemon_->started()) << "see " << daemon_->log_path();
  }

  CommandResult Cli(std::vector<std::string> args) {
    args.insert(args.begin(), {WHEELWEAR_BINARY, "--server", daemon_->address()});
    return RunCommand(args, std::chrono::seconds(300));
  }

  // A sweep file over the quickstart case, shortened to 1 s of simulated time.
  std::string SweepFile(const json& parameters) {
    const json base = QuickstartCase(1.0);
    const auto path = dir_.path() / ("sweep-" + std::to_string(files_++) + ".json");
    std::ofstream(path) << json{{"base", base}, {"parameters", parameters}}.dump(2);
    return path.string();
  }

  TempDir dir_;
  std::unique_ptr<DaemonProcess> daemon_;
  int files_ = 0;
};

std::vector<std::vector<std::string>> ReadCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::vector<std::string> cells;
    std::istringstream in(line);
    for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

// A range and a list give 3 x 2 jobs, each labelled with its values; the table has one row per
// job with the wear rates of its result.
TEST_F(SweepTest, RunsEveryCombinationAndTabulatesTheResults) {
  const std::string file =
      SweepFile({{{"path", "speed_m_per_s"}, {"range", {{"start", 18}, {"stop", 22}, {"step", 2}}}},
                 {{"path", "track.seed"}, {"values", {1, 2}}}});
  const auto csv_path = dir_.path() / "table.csv";
  const auto run =
      Cli({"sweep", file, "--label", "study=speeds", "--wait", "--csv", csv_path.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err << run.out;
  const std::string sweep_id = run.out.substr(0, run.out.find(' '));

  const auto rows = ReadCsv(Slurp(csv_path));
  ASSERT_EQ(rows.size(), 7u);
  ASSERT_GE(rows[0].size(), 12u);
  EXPECT_EQ(rows[0][0], "job_id");
  EXPECT_EQ(rows[0][1], "speed_m_per_s");
  EXPECT_EQ(rows[0][2], "track.seed");
  EXPECT_EQ(rows[0][4], "relative_wear_rate_LF");
  std::set<std::pair<std::string, std::string>> combinations;
  for (size_t i = 1; i < rows.size(); ++i) {
    const auto& row = rows[i];
    combinations.insert({row[1], row[2]});
    EXPECT_EQ(row[3], "SUCCEEDED");
    const auto result = Cli({"result", row[0], "--json"});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    const double lf = json::parse(result.out).at("wheels").at("LF").at("relative_wear_rate");
    EXPECT_NEAR(std::stod(row[4]), lf, 1e-5 * lf) << row[0];  // the table prints 6 digits
    // The job's own spec carries the combination's values.
    const auto shown = json::parse(Cli({"show", row[0], "--json"}).out);
    EXPECT_EQ(shown.at("labels").at("speed_m_per_s"), row[1]);
    EXPECT_EQ(shown.at("labels").at("track.seed"), row[2]);
    EXPECT_EQ(shown.at("labels").at("study"), "speeds");
  }
  EXPECT_EQ(combinations,
            (std::set<std::pair<std::string, std::string>>{
                {"18", "1"}, {"18", "2"}, {"20", "1"}, {"20", "2"}, {"22", "1"}, {"22", "2"}}));

  const auto status = Cli({"sweep-status", sweep_id, "--json"});
  ASSERT_EQ(status.exit_code, 0) << status.err;
  const json view = json::parse(status.out);
  EXPECT_EQ(view.at("state_counts").at("SUCCEEDED"), 6);
  EXPECT_DOUBLE_EQ(view.at("progress").get<double>(), 1.0);
  EXPECT_EQ(view.at("job_ids").size(), 6u);

  const auto listed = Cli({"jobs", "--sweep", sweep_id, "--json"});
  ASSERT_EQ(listed.exit_code, 0) << listed.err;
  EXPECT_EQ(json::parse(listed.out).size(), 6u);
}

// Each refusal names the parameter or the combination and the field, and nothing is stored.
TEST_F(SweepTest, RefusesBadSweepsNamingTheFieldAndStoresNothing) {
  struct Bad {
    json parameters;
    std::string message;
  };
  const std::vector<Bad> cases = {
      {{{{"path", "speed_m_per_sec"}, {"values", {20}}}}, "combination 0 (speed_m_per_sec=20)"},
      {{{{"path", "speed_m_per_s"}, {"values", {20, -5}}}},
       "combination 1 (speed_m_per_s=-5): spec.speed_m_per_s"},
      {{{{"path", "speed_m_per_s"}, {"range", {{"start", 0}, {"stop", 5000}, {"step", 1}}}}},
       "more than the limit of 1000"},
      {{{{"path", "speed_m_per_s"}, {"range", {{"start", 10}, {"stop", 20}}}}},
       "parameters[0].range.step: must be > 0"},
      {{{{"path", ""}, {"values", {1}}}}, "parameters[0].path: is empty"},
      {{{{"path", "track.seed"}, {"values", {1, 2}}}, {{"path", "track.seed"}, {"values", {3}}}},
       "parameters[1].path: \"track.seed\" is given twice"},
  };
  for (const auto& c : cases) {
    const auto r = Cli({"sweep", SweepFile(c.parameters)});
    EXPECT_EQ(r.exit_code, 2) << c.message;
    EXPECT_THAT(r.err, HasSubstr(c.message));
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  const auto jobs = Cli({"jobs", "--json"});
  ASSERT_EQ(jobs.exit_code, 0) << jobs.err;
  EXPECT_EQ(json::parse(jobs.out).size(), 0u);

  const auto unknown = Cli({"sweep-status", "s-nope"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.err, HasSubstr("no sweep s-nope"));
}

// Sending the same sweep again with its request id returns the sweep it made.
TEST_F(SweepTest, SubmissionIsIdempotentByRequestId) {
  const std::string file = SweepFile({{{"path", "track.seed"}, {"values", {1, 2}}}});
  const auto first = Cli({"sweep", file, "--request-id", "req-7", "--json"});
  const auto second = Cli({"sweep", file, "--request-id", "req-7", "--json"});
  ASSERT_EQ(first.exit_code, 0) << first.err;
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_EQ(json::parse(first.out), json::parse(second.out));
  EXPECT_EQ(json::parse(first.out).at("job_ids").size(), 2u);
  EXPECT_EQ(json::parse(Cli({"jobs", "--json"}).out).size(), 2u);
}

}  // namespace
}  // namespace wheelwear::testing
