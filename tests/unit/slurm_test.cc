// Reading what `scontrol show job -o` prints (Slurm 22.05, as seen on the local cluster).
#include "server/slurm.h"

#include <gtest/gtest.h>

namespace wheelwear::server {
namespace {

TEST(Slurm, ParsesRunningFinishedAndPendingArrayTasks) {
  const std::string text =
      "JobId=31 ArrayJobId=30 ArrayTaskId=0 JobName=wheelwear UserId=root(0) JobState=COMPLETED "
      "Reason=None Dependency=(null) ExitCode=0:0 RunTime=00:00:01\n"
      "JobId=32 ArrayJobId=30 ArrayTaskId=1 JobName=wheelwear JobState=FAILED "
      "Reason=NonZeroExitCode ExitCode=0:9\n"
      "JobId=30 ArrayJobId=30 ArrayTaskId=2-4,7%2 JobName=wheelwear JobState=PENDING "
      "Reason=Resources ExitCode=0:0\n"
      "JobId=40 JobName=other JobState=RUNNING Reason=None ExitCode=0:0\n";
  const auto jobs = Slurm::ParseShowJob(text);
  ASSERT_EQ(jobs.size(), 7u);
  EXPECT_EQ(jobs.at("30_0").state, "COMPLETED");
  EXPECT_EQ(jobs.at("30_1").state, "FAILED");
  EXPECT_EQ(jobs.at("30_1").exit_code, "0:9");
  EXPECT_EQ(jobs.at("30_1").reason, "NonZeroExitCode");
  for (const char* pending : {"30_2", "30_3", "30_4", "30_7"}) {
    EXPECT_EQ(jobs.at(pending).state, "PENDING") << pending;
  }
  EXPECT_EQ(jobs.count("30_5"), 0u);
  EXPECT_EQ(jobs.at("40").state, "RUNNING");
  EXPECT_TRUE(Slurm::ParseShowJob("No jobs in the system\n").empty());
}

TEST(Slurm, KnowsWhichStatesHaveEnded) {
  for (const char* s :
       {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "OUT_OF_MEMORY"}) {
    EXPECT_TRUE(Slurm::Ended(s)) << s;
  }
  for (const char* s : {"PENDING", "RUNNING", "CONFIGURING", "COMPLETING", "SUSPENDED"}) {
    EXPECT_FALSE(Slurm::Ended(s)) << s;
  }
}

}  // namespace
}  // namespace wheelwear::server
