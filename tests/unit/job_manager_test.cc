// The job lifecycle in process, with a real SQLite file and the local executor, and no gRPC
// server: submissions, watchers reading events from memory and storage while the runs write,
// a cancellation and a deletion. Its threads (workers, the event writer, watchers) make it the
// case the ThreadSanitizer pass (scripts/test.sh --tsan) checks.
#include "server/job_manager.h"

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <thread>

#include <gtest/gtest.h>

namespace wheelwear::server {
namespace {

v1::SubmitJobRequest ShortJob(double simulated_time_s, bool wear) {
  v1::SubmitJobRequest request;
  v1::JobSpec* spec = request.mutable_spec();
  spec->mutable_wheel_profile()->set_name("aar-1in20");
  spec->mutable_rail_profile()->set_name("rail-132re");
  spec->set_speed_m_per_s(20.1168);
  spec->set_simulated_time_s(simulated_time_s);
  spec->set_dynamics_only(!wear);
  if (wear) spec->mutable_wear()->set_scale_factor(0.03);
  return request;
}

class JobManagerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/wheelwear-jm-XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    dir_ = pattern;
    ASSERT_TRUE(storage::Database::Open(dir_ / "wheelwear.db", &db_).ok());
    ASSERT_TRUE(storage::Database::Open(dir_ / "wheelwear.db", &reader_).ok());
    JobManagerOptions options;
    options.workers = 2;
    jobs_ = std::make_unique<JobManager>(db_.get(), options, reader_.get());
    jobs_->Start("127.0.0.1:0");
  }
  void TearDown() override {
    jobs_.reset();
    reader_.reset();
    db_.reset();
    std::filesystem::remove_all(dir_);
  }
  // Every event of a job to its end, as a watcher reads them.
  std::vector<JobManager::EventPtr> WatchToEnd(const std::string& id) {
    std::vector<JobManager::EventPtr> all;
    for (int round = 0; round < 10000; ++round) {
      std::vector<JobManager::EventPtr> events;
      bool ended = false;
      const std::uint64_t after = all.empty() ? 0 : all.back()->seq();
      EXPECT_TRUE(
          jobs_->Events(id, after, std::chrono::milliseconds(200), true, &events, &ended).ok());
      all.insert(all.end(), events.begin(), events.end());
      if (ended) break;
    }
    return all;
  }

  std::filesystem::path dir_;
  std::unique_ptr<storage::Database> db_;
  std::unique_ptr<storage::Database> reader_;
  std::unique_ptr<JobManager> jobs_;
};

TEST_F(JobManagerTest, RunsWatchesCancelsAndDeletesWithEveryEventOnce) {
  // First, so that a worker is running it when it is cancelled.
  v1::Job long_job;
  ASSERT_TRUE(jobs_->Submit(ShortJob(600, false), &long_job).ok());
  std::vector<std::string> ids;
  for (double t : {1.0, 1.5, 1.0}) {
    v1::Job job;
    ASSERT_TRUE(jobs_->Submit(ShortJob(t, true), &job).ok());
    ids.push_back(job.job_id());
  }

  // Three watchers per job at once, while the runs write.
  std::vector<std::vector<JobManager::EventPtr>> seen(ids.size() * 3);
  std::vector<std::thread> watchers;
  for (size_t i = 0; i < seen.size(); ++i) {
    watchers.emplace_back([&, i] { seen[i] = WatchToEnd(ids[i / 3]); });
  }
  while (true) {  // running (its first progress report stored)
    v1::Job j;
    ASSERT_TRUE(jobs_->Get(long_job.job_id(), &j).ok());
    if (j.progress() > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  v1::Job cancelled;
  ASSERT_TRUE(jobs_->Cancel(long_job.job_id(), &cancelled).ok());
  for (auto& t : watchers) t.join();

  for (size_t i = 0; i < seen.size(); ++i) {
    ASSERT_FALSE(seen[i].empty());
    for (size_t k = 0; k < seen[i].size(); ++k) EXPECT_EQ(seen[i][k]->seq(), k + 1);
    EXPECT_EQ(seen[i].back()->state().state(), v1::JOB_STATE_SUCCEEDED);
    // Light events: snapshots without their points.
    for (const auto& e : seen[i]) {
      if (e->has_snapshot()) {
        EXPECT_EQ(e->snapshot().y_m_size(), 0);
      }
    }
    EXPECT_EQ(seen[i].size(), seen[i - i % 3].size());  // every watcher of a job saw the same
  }
  const auto last = WatchToEnd(long_job.job_id());
  ASSERT_FALSE(last.empty());
  EXPECT_EQ(last.back()->state().state(), v1::JOB_STATE_CANCELLED);

  v1::Result result;
  ASSERT_TRUE(jobs_->Result(ids[0], &result).ok());
  EXPECT_EQ(result.wheels_size(), 4);
  ASSERT_TRUE(jobs_->Delete(ids[0]).ok());
  v1::Job gone;
  EXPECT_EQ(jobs_->Get(ids[0], &gone).error_code(), grpc::StatusCode::NOT_FOUND);
  v1::ServerStatus status;
  ASSERT_TRUE(jobs_->Status(&status).ok());
  EXPECT_EQ(status.writer().dropped(), 0u);
  EXPECT_EQ(status.jobs_by_state().at("SUCCEEDED"), 2u);
}

}  // namespace
}  // namespace wheelwear::server
