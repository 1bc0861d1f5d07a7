// The daemon's limits, each set on its command line, each refusing with a clear message; and
// its status: queue, running jobs, stored jobs by state, throughput and the limits in force.
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/integration/process.h"

namespace wheelwear::testing {
namespace {

using ::testing::HasSubstr;
using json = nlohmann::json;

class LimitsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    daemon_ = std::make_unique<DaemonProcess>(
        WHEELWEARD_BINARY, dir_.path() / "data",
        std::vector<std::string>{"--workers", "1", "--max-queue", "2", "--max-simulated-time-s",
                                 "60", "--max-profile-points", "100", "--max-message-bytes",
                                 "65536"});
    ASSERT_TRUE(daemon_->started()) << "see " << daemon_->log_path();
  }
  CommandResult Cli(std::vector<std::string> args) {
    args.insert(args.begin(), {WHEELWEAR_BINARY, "--server", daemon_->address()});
    return RunCommand(args, std::chrono::seconds(120));
  }
  std::string Case(double simulated_time_s) {
    const json c = QuickstartCase(simulated_time_s);
    const auto path = dir_.path() / ("case-" + std::to_string(simulated_time_s) + ".json");
    std::ofstream(path) << c.dump();
    return path.string();
  }
  // A smooth wheel-like profile of n points in the text format (lateral, vertical in mm).
  std::string Profile(int n) {
    const auto path = dir_.path() / ("profile-" + std::to_string(n) + ".txt");
    std::ofstream out(path);
    out << "# a test profile\n";
    for (int i = 0; i < n; ++i) {
      const double y = -60.0 + 130.0 * i / (n - 1);
      out << y << " " << 0.05 * y << "\n";
    }
    return path.string();
  }
  TempDir dir_;
  std::unique_ptr<DaemonProcess> daemon_;
};

TEST_F(LimitsTest, EachLimitIsSettableAndRefusesClearly) {
  // One worker and a queue of 2: of five long jobs submitted at once, at most three are taken.
  int accepted = 0;
  for (int i = 0; i < 5; ++i) {
    const auto r = Cli({"submit", Case(50)});
    if (r.exit_code == 0) {
      ++accepted;
    } else {
      EXPECT_EQ(r.exit_code, 3);
      // RESOURCE_EXHAUSTED in the CLI's own words (not "unreachable").
      EXPECT_THAT(r.err, HasSubstr("is at a limit: the queue is full (2 jobs)"));
    }
  }
  EXPECT_GE(accepted, 2);
  EXPECT_LE(accepted, 3);

  const auto too_long = Cli({"submit", Case(100)});
  EXPECT_EQ(too_long.exit_code, 2);
  EXPECT_THAT(too_long.err,
              HasSubstr("spec.simulated_time_s: more than this daemon's limit of 60"));

  const auto too_many_points =
      Cli({"profiles", "upload", Profile(500), "--name", "p500", "--kind", "wheel"});
  EXPECT_EQ(too_many_points.exit_code, 2);
  EXPECT_THAT(too_many_points.err, HasSubstr("500 points, more than this daemon's limit of 100"));

  // 20,000 points do not fit in a 64 KiB message: gRPC refuses before the daemon reads it.
  const auto too_big =
      Cli({"profiles", "upload", Profile(20000), "--name", "p20k", "--kind", "wheel"});
  EXPECT_EQ(too_big.exit_code, 3);
  EXPECT_THAT(too_big.err, HasSubstr("is at a limit: "));
  EXPECT_THAT(too_big.err, HasSubstr("larger than max"));

  const auto status = Cli({"status", "--json"});
  ASSERT_EQ(status.exit_code, 0) << status.err;
  const json s = json::parse(status.out);
  EXPECT_EQ(s.at("executor"), "local");
  EXPECT_EQ(s.at("workers"), 1);
  EXPECT_EQ(s.at("running"), 1);
  EXPECT_EQ(s.at("queue_length").get<int>(), accepted - 1);
  EXPECT_EQ(s.at("jobs_by_state").at("QUEUED").get<int>(), accepted - 1);
  EXPECT_EQ(s.at("limits").at("max_queue"), 2);
  EXPECT_EQ(s.at("limits").at("max_profile_points"), 100);
  EXPECT_EQ(s.at("limits").at("max_simulated_time_s"), 60.0);
  EXPECT_EQ(s.at("limits").at("max_message_bytes"), 65536);
}

// Throughput counts the jobs that ended and the simulated time they covered.
TEST_F(LimitsTest, StatusReportsThroughput) {
  for (int i = 0; i < 2; ++i) {
    const auto r = Cli({"submit", Case(1), "--watch"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const json s = json::parse(Cli({"status", "--json"}).out);
  EXPECT_EQ(s.at("jobs_ended_recently"), 2);
  EXPECT_GT(s.at("jobs_per_minute").get<double>(), 0);
  // 2 s simulated over the daemon's uptime so far.
  EXPECT_NEAR(s.at("simulated_s_per_wall_s").get<double>() * s.at("uptime_s").get<double>(), 2.0,
              0.2);
  EXPECT_EQ(s.at("jobs_by_state").at("SUCCEEDED"), 2);
  const auto text = Cli({"status"});
  EXPECT_THAT(text.out, HasSubstr("2 jobs ended"));
}

}  // namespace
}  // namespace wheelwear::testing
