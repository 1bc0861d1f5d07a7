// The stores on real SQLite files in temporary folders.
#include <unistd.h>

#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sqlite3.h>

#include "storage/stores.h"

namespace wheelwear::storage {
namespace {

using ::testing::HasSubstr;

class Stores : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl =
        (std::filesystem::temp_directory_path() / "wheelwear-stores-XXXXXX").string();
    dir_ = mkdtemp(tmpl.data());
    ASSERT_TRUE(Database::Open(dir_ / Database::kFileName, &db_).ok());
  }
  void TearDown() override {
    db_.reset();
    std::filesystem::remove_all(dir_);
  }
  v1::Job MakeJob(const std::string& id, const std::string& request = "",
                  std::map<std::string, std::string> labels = {}) {
    v1::Job j;
    j.set_job_id(id);
    j.set_client_request_id(request);
    j.mutable_spec()->set_speed_m_per_s(20.1168);
    for (const auto& [k, v] : labels) (*j.mutable_labels())[k] = v;
    return j;
  }
  std::filesystem::path dir_;
  std::unique_ptr<Database> db_;
};

TEST_F(Stores, ProfilesRoundTripListAndDelete) {
  ProfileStore profiles(db_.get());
  v1::Profile p;
  p.set_name("worn-42");
  p.set_kind(v1::PROFILE_KIND_WHEEL);
  p.set_source("measured");
  for (int i = 0; i < 30; ++i) {
    p.add_y_m(1e-3 * i);
    p.add_z_m(5e-5 * i);
  }
  ASSERT_TRUE(profiles.Put(p, false, 1000).ok());
  EXPECT_EQ(profiles.Put(p, false, 2000).code(), Status::Code::kAlreadyExists);
  EXPECT_TRUE(profiles.Put(p, true, 3000).ok());
  v1::Profile back;
  ASSERT_TRUE(profiles.Get("worn-42", &back).ok());
  EXPECT_EQ(back.y_m_size(), 30);
  EXPECT_EQ(back.z_m(7), p.z_m(7));
  EXPECT_EQ(back.content_hash().size(), 16u);
  v1::Profile rail = p;
  rail.set_name("rail-x");
  rail.set_kind(v1::PROFILE_KIND_RAIL);
  ASSERT_TRUE(profiles.Put(rail, false, 4000).ok());
  std::vector<v1::Profile> list;
  ASSERT_TRUE(profiles.List(v1::PROFILE_KIND_WHEEL, 10, "", &list).ok());
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].name(), "worn-42");
  EXPECT_EQ(list[0].y_m_size(), 0);  // listed without points
  EXPECT_TRUE(profiles.Delete("worn-42").ok());
  EXPECT_EQ(profiles.Get("worn-42", &back).code(), Status::Code::kNotFound);
  EXPECT_EQ(profiles.Delete("worn-42").code(), Status::Code::kNotFound);
}

TEST_F(Stores, JobsAreIdempotentForARequestIdAndFilterAndPage) {
  JobStore jobs(db_.get());
  ASSERT_TRUE(jobs.Create(MakeJob("j1", "req-1", {{"sweep", "a"}}), 100, nullptr).ok());
  v1::Job existing;
  const Status again = jobs.Create(MakeJob("j9", "req-1"), 101, &existing);
  EXPECT_EQ(again.code(), Status::Code::kAlreadyExists);
  EXPECT_EQ(existing.job_id(), "j1");
  ASSERT_TRUE(jobs.Create(MakeJob("j2", "", {{"sweep", "a"}, {"speed", "45"}}), 200, nullptr).ok());
  ASSERT_TRUE(jobs.Create(MakeJob("j3", "", {{"sweep", "b"}}), 300, nullptr).ok());
  ASSERT_TRUE(jobs.SetState("j2", v1::JOB_STATE_RUNNING, "", 250).ok());
  ASSERT_TRUE(jobs.SetState("j3", v1::JOB_STATE_SUCCEEDED, "", 400).ok());
  v1::Job j3;
  ASSERT_TRUE(jobs.Get("j3", &j3).ok());
  EXPECT_EQ(j3.state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(j3.labels().at("sweep"), "b");
  EXPECT_DOUBLE_EQ(j3.spec().speed_m_per_s(), 20.1168);

  std::vector<v1::Job> out;
  JobFilter by_label;
  by_label.labels = {{"sweep", "a"}};
  ASSERT_TRUE(jobs.List(by_label, &out).ok());
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].job_id(), "j1");
  out.clear();
  JobFilter by_state;
  by_state.state = v1::JOB_STATE_RUNNING;
  ASSERT_TRUE(jobs.List(by_state, &out).ok());
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].job_id(), "j2");
  // Paging: two at a time, in creation order.
  out.clear();
  JobFilter page;
  page.limit = 2;
  ASSERT_TRUE(jobs.List(page, &out).ok());
  ASSERT_EQ(out.size(), 2u);
  page.after_job_id = out.back().job_id();
  out.clear();
  ASSERT_TRUE(jobs.List(page, &out).ok());
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].job_id(), "j3");
}

// Jobs made in the same millisecond (a sweep's, or quick submissions) list in the order they were
// made, page after page, not in the order of their random ids (JobsTest once listed four quick
// submissions out of order).
TEST_F(Stores, JobsOfOneMillisecondListInTheOrderTheyWereMade) {
  JobStore jobs(db_.get());
  const std::vector<std::string> ids = {"j-f3", "j-0a", "j-c7", "j-51", "j-9e"};
  for (const std::string& id : ids) ASSERT_TRUE(jobs.Create(MakeJob(id), 500, nullptr).ok());
  std::vector<std::string> listed;
  JobFilter page;
  page.limit = 2;
  for (int pages = 0; pages < 5; ++pages) {
    std::vector<v1::Job> out;
    ASSERT_TRUE(jobs.List(page, &out).ok());
    if (out.empty()) break;
    for (const v1::Job& j : out) listed.push_back(j.job_id());
    page.after_job_id = out.back().job_id();
  }
  EXPECT_EQ(listed, ids);
}

TEST_F(Stores, EventsSnapshotsResultsCheckpointsAndCascade) {
  JobStore jobs(db_.get());
  ASSERT_TRUE(jobs.Create(MakeJob("j1"), 1, nullptr).ok());
  EventLog events(db_.get());
  std::vector<v1::JobEvent> batch;
  for (int i = 1; i <= 10; ++i) {
    v1::JobEvent e;
    e.set_seq(static_cast<std::uint64_t>(i));
    e.mutable_progress()->set_fraction(0.1 * i);
    batch.push_back(e);
  }
  ASSERT_TRUE(events.Append("j1", batch).ok());
  std::vector<v1::JobEvent> after;
  ASSERT_TRUE(events.ReadAfter("j1", 7, 100, &after).ok());
  ASSERT_EQ(after.size(), 3u);
  EXPECT_EQ(after[0].seq(), 8u);
  EXPECT_DOUBLE_EQ(after[2].progress().fraction(), 1.0);
  std::uint64_t last = 0;
  ASSERT_TRUE(events.LastSeq("j1", &last).ok());
  EXPECT_EQ(last, 10u);
  // A repeated sequence number is refused, and the whole batch with it.
  EXPECT_FALSE(events.Append("j1", {batch[0]}).ok());
  // Events of a job that does not exist are refused (foreign key).
  EXPECT_FALSE(events.Append("nope", {batch[0]}).ok());

  SnapshotStore snapshots(db_.get());
  for (int k = 0; k < 5; ++k) {
    v1::ProfileSnapshot s;
    s.set_wheel(v1::WHEEL_LF);
    s.set_sequence(static_cast<std::uint32_t>(k));
    s.set_distance_m(10.0 * k);
    s.set_wear_volume_m3(1e-7 * k);
    s.add_y_m(0.0);
    s.add_z_m(1e-6 * k);
    ASSERT_TRUE(snapshots.Put("j1", s).ok());
  }
  std::vector<v1::ProfileSnapshot> history;
  ASSERT_TRUE(snapshots.History("j1", v1::WHEEL_LF, 15.0, 35.0, &history).ok());
  ASSERT_EQ(history.size(), 2u);
  EXPECT_EQ(history[0].sequence(), 2u);
  history.clear();
  ASSERT_TRUE(snapshots.History("j1", v1::WHEEL_LF, 0, 0, &history).ok());
  EXPECT_EQ(history.size(), 5u);
  history.clear();
  ASSERT_TRUE(snapshots.History("j1", v1::WHEEL_RR, 0, 0, &history).ok());
  EXPECT_TRUE(history.empty());

  ResultStore results(db_.get());
  v1::Result r;
  r.set_status("completed");
  r.set_distance_m(201.168);
  ASSERT_TRUE(results.Put("j1", r).ok());
  v1::Result back;
  ASSERT_TRUE(results.Get("j1", &back).ok());
  EXPECT_EQ(back.status(), "completed");

  CheckpointStore checkpoints(db_.get());
  ASSERT_TRUE(checkpoints.Put("j1", 10, 4.5, std::string("\x01\x02\x00\x03", 4)).ok());
  std::uint64_t seq = 0;
  double t = 0;
  std::string state;
  ASSERT_TRUE(checkpoints.Get("j1", &seq, &t, &state).ok());
  EXPECT_EQ(seq, 10u);
  EXPECT_DOUBLE_EQ(t, 4.5);
  EXPECT_EQ(state.size(), 4u);
  // A newer one replaces it; deleting it leaves the job.
  ASSERT_TRUE(checkpoints.Put("j1", 12, 5.0, "newer").ok());
  ASSERT_TRUE(checkpoints.Get("j1", &seq, &t, &state).ok());
  EXPECT_EQ(seq, 12u);
  EXPECT_EQ(state, "newer");
  ASSERT_TRUE(checkpoints.Delete("j1").ok());
  EXPECT_EQ(checkpoints.Get("j1", &seq, &t, &state).code(), Status::Code::kNotFound);
  ASSERT_TRUE(checkpoints.Put("j1", 12, 5.0, "again").ok());

  // Deleting the job removes everything of it.
  ASSERT_TRUE(jobs.Delete("j1").ok());
  after.clear();
  ASSERT_TRUE(events.ReadAfter("j1", 0, 100, &after).ok());
  EXPECT_TRUE(after.empty());
  EXPECT_EQ(results.Get("j1", &back).code(), Status::Code::kNotFound);
  EXPECT_EQ(checkpoints.Get("j1", &seq, &t, &state).code(), Status::Code::kNotFound);
}

// A read-only database gives a clear error and leaves the committed rows intact. The connection
// is made read-only by PRAGMA query_only (file permissions do not stop root, who runs CI).
TEST_F(Stores, ReadOnlyDatabaseFailsClearlyAndKeepsItsRows) {
  JobStore jobs(db_.get());
  ASSERT_TRUE(jobs.Create(MakeJob("kept"), 1, nullptr).ok());
  ASSERT_EQ(sqlite3_exec(db_->handle(), "PRAGMA query_only = ON", nullptr, nullptr, nullptr),
            SQLITE_OK);
  const Status w = jobs.Create(MakeJob("new"), 2, nullptr);
  EXPECT_EQ(w.code(), Status::Code::kReadOnly) << w.message();
  EXPECT_THAT(w.message(), HasSubstr("job new"));
  ASSERT_EQ(sqlite3_exec(db_->handle(), "PRAGMA query_only = OFF", nullptr, nullptr, nullptr),
            SQLITE_OK);
  v1::Job kept;
  EXPECT_TRUE(jobs.Get("kept", &kept).ok());
  EXPECT_EQ(jobs.Get("new", &kept).code(), Status::Code::kNotFound);
}

}  // namespace
}  // namespace wheelwear::storage

namespace wheelwear::storage {
namespace {

// A sweep is stored with all of its jobs, in order, or not at all; its request id makes a retry
// return the first sweep.
TEST_F(Stores, SweepsAreCreatedWholeAndReadBackInOrder) {
  v1::SubmitSweepRequest request;
  request.set_client_request_id("sweep-req-1");
  auto* p = request.add_parameters();
  p->set_path("speed_m_per_s");
  p->mutable_values()->add_values()->set_number_value(20.1168);
  std::vector<v1::Job> jobs = {MakeJob("j-b", "", {{"sweep", "s-1"}}),
                               MakeJob("j-a", "", {{"sweep", "s-1"}})};
  SweepStore sweeps(db_.get());
  std::string existing;
  ASSERT_TRUE(sweeps.Create("s-1", request, jobs, 1000, &existing).ok());

  v1::SubmitSweepRequest back;
  std::int64_t created = 0;
  std::vector<std::string> ids;
  ASSERT_TRUE(sweeps.Get("s-1", &back, &created, &ids).ok());
  EXPECT_EQ(back.parameters(0).path(), "speed_m_per_s");
  EXPECT_EQ(created, 1000);
  EXPECT_EQ(ids, (std::vector<std::string>{"j-b", "j-a"}));  // combination order, not by id

  const Status again = sweeps.Create("s-2", request, {MakeJob("j-c")}, 2000, &existing);
  EXPECT_EQ(again.code(), Status::Code::kAlreadyExists);
  EXPECT_EQ(existing, "s-1");
  v1::Job none;
  EXPECT_EQ(JobStore(db_.get()).Get("j-c", &none).code(), Status::Code::kNotFound);

  // A job id already taken fails the whole sweep: neither the sweep nor its other jobs remain.
  v1::SubmitSweepRequest other;
  const Status clash =
      sweeps.Create("s-3", other, {MakeJob("j-new"), MakeJob("j-a")}, 3000, &existing);
  EXPECT_FALSE(clash.ok());
  EXPECT_EQ(JobStore(db_.get()).Get("j-new", &none).code(), Status::Code::kNotFound);
  EXPECT_EQ(sweeps.Get("s-3", &back, &created, &ids).code(), Status::Code::kNotFound);
}

TEST_F(Stores, ExecutorRecordsRoundTripAndGoWithTheirJob) {
  ASSERT_TRUE(JobStore(db_.get()).Create(MakeJob("j-1"), 1, nullptr).ok());
  ExecutorStore executors(db_.get());
  ASSERT_TRUE(executors.Put("j-1", "slurm", "secret-token", 5000).ok());
  ASSERT_TRUE(executors.SetExternalId("j-1", "12_3").ok());
  ASSERT_TRUE(executors.SetReportedSeq("j-1", 42).ok());
  ExecutorJob record;
  ASSERT_TRUE(executors.Get("j-1", &record).ok());
  EXPECT_EQ(record.executor, "slurm");
  EXPECT_EQ(record.external_id, "12_3");
  EXPECT_EQ(record.token, "secret-token");
  EXPECT_EQ(record.reported_seq, 42u);
  EXPECT_EQ(record.submitted_at_ms, 5000);
  // A new attempt starts afresh.
  ASSERT_TRUE(executors.Put("j-1", "slurm", "new-token", 6000).ok());
  ASSERT_TRUE(executors.Get("j-1", &record).ok());
  EXPECT_EQ(record.external_id, "");
  EXPECT_EQ(record.reported_seq, 0u);
  ASSERT_TRUE(JobStore(db_.get()).Delete("j-1").ok());
  EXPECT_EQ(executors.Get("j-1", &record).code(), Status::Code::kNotFound);
}

}  // namespace
}  // namespace wheelwear::storage
