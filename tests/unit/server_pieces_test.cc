// The pieces of the service in process, each with a fake of what it needs: the sweep expansion
// (pure), the request checks, and the local executor driven by a fake JobHost (no database, no
// daemon).
#include <deque>
#include <map>
#include <mutex>

#include <gmock/gmock.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include "api/jobspec.h"
#include "server/local_executor.h"
#include "server/request_checks.h"
#include "server/sweep_expansion.h"

namespace wheelwear::server {
namespace {

using ::testing::HasSubstr;

v1::JobSpec ShortSpec(double simulated_time_s) {
  v1::JobSpec spec;
  spec.mutable_wheel_profile()->set_name("aar-1in20");
  spec.mutable_rail_profile()->set_name("rail-132re");
  spec.set_speed_m_per_s(20.1168);
  spec.set_simulated_time_s(simulated_time_s);
  spec.set_dynamics_only(true);
  return spec;
}

v1::SubmitSweepRequest Sweep(const std::string& json) {
  v1::SubmitSweepRequest request;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &request).ok()) << json;
  *request.mutable_base() = ShortSpec(1);
  return request;
}

const SpecCheck kAccept = [](const v1::JobSpec&, const std::string&) { return grpc::Status::OK; };

TEST(SweepExpansion, TheProductInOdometerOrderWithItsLabels) {
  const auto request = Sweep(R"({"parameters": [
      {"path": "speed_m_per_s", "values": [10, 20]},
      {"path": "track.seed", "range": {"start": 1, "stop": 3, "step": 1}}],
      "labels": {"study": "s1"}})");
  std::vector<v1::Job> jobs;
  ASSERT_TRUE(ExpandSweep(request, 100, "s-1", kAccept, &jobs).ok());
  ASSERT_EQ(jobs.size(), 6u);
  const double speeds[] = {10, 10, 10, 20, 20, 20};
  const std::uint64_t seeds[] = {1, 2, 3, 1, 2, 3};
  for (size_t i = 0; i < jobs.size(); ++i) {
    EXPECT_EQ(jobs[i].spec().speed_m_per_s(), speeds[i]) << i;
    EXPECT_EQ(jobs[i].spec().track().seed(), seeds[i]) << i;
    EXPECT_EQ(jobs[i].labels().at("sweep"), "s-1");
    EXPECT_EQ(jobs[i].labels().at("study"), "s1");
    EXPECT_EQ(jobs[i].labels().at("track.seed"), std::to_string(seeds[i]));  // "2", not "2.0"
    EXPECT_EQ(jobs[i].spec().simulated_time_s(), 1.0);  // the base's, untouched
    EXPECT_EQ(jobs[i].job_id().rfind("j-", 0), 0u);
  }
  EXPECT_NE(jobs[0].job_id(), jobs[1].job_id());
}

// A wheel's own profile and radius are parameters as any field is: a study of one measured
// wheel among new ones.
TEST(SweepExpansion, AWheelsOwnProfileAndRadiusArePaths) {
  const auto request = Sweep(R"({"parameters": [
      {"path": "wheel_profiles.rf.name", "values": ["heumann", "aar-1in20"]},
      {"path": "wheel_radii_m.rf", "values": [0.418, 0.419]}]})");
  std::vector<v1::Job> jobs;
  ASSERT_TRUE(ExpandSweep(request, 100, "s-1", kAccept, &jobs).ok());
  ASSERT_EQ(jobs.size(), 4u);
  EXPECT_EQ(jobs[0].spec().wheel_profiles().rf().name(), "heumann");
  EXPECT_EQ(jobs[0].spec().wheel_radii_m().rf(), 0.418);
  EXPECT_EQ(jobs[3].spec().wheel_profiles().rf().name(), "aar-1in20");
  EXPECT_EQ(jobs[3].spec().wheel_radii_m().rf(), 0.419);
  EXPECT_FALSE(jobs[3].spec().wheel_profiles().has_lf());  // the others stay the case's wheel
  EXPECT_EQ(jobs[1].labels().at("wheel_profiles.rf.name"), "heumann");
}

TEST(SweepExpansion, RefusesNamingTheParameterOrTheCombination) {
  std::vector<v1::Job> jobs;
  auto message = [&](const v1::SubmitSweepRequest& r, size_t limit, const SpecCheck& check) {
    jobs.clear();
    const grpc::Status s = ExpandSweep(r, limit, "s-1", check, &jobs);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    return s.error_message();
  };
  EXPECT_THAT(message(Sweep(R"({"parameters": [{"path": "speed_m_per_s", "values": [1, 2, 3]},
                                               {"path": "track.seed", "values": [1, 2]}]})"),
                      5, kAccept),
              HasSubstr("parameters: 6 combinations, more than the limit of 5"));
  EXPECT_THAT(message(Sweep(R"({"parameters": [{"path": "speed_m_per_s",
                                "range": {"start": 1, "stop": 1e300, "step": 1e-300}}]})"),
                      1000, kAccept),
              HasSubstr("parameters[0].range: inf values"));
  EXPECT_THAT(message(Sweep(R"({"parameters": [{"path": "sweep", "values": [1]}]})"), 10, kAccept),
              HasSubstr("parameters[0].path: \"sweep\" is given twice or is reserved"));
  EXPECT_THAT(
      message(Sweep(R"({"parameters": [{"path": "no_such_field", "values": [1]}]})"), 10, kAccept),
      HasSubstr("combination 0 (no_such_field=1): case file:"));
  const SpecCheck slow_only = [](const v1::JobSpec& spec, const std::string& field) {
    return spec.speed_m_per_s() > 15
               ? grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, field + "speed_m_per_s: too fast")
               : grpc::Status::OK;
  };
  EXPECT_THAT(message(Sweep(R"({"parameters": [{"path": "speed_m_per_s", "values": [10, 20]}]})"),
                      10, slow_only),
              HasSubstr("combination 1 (speed_m_per_s=20): spec.speed_m_per_s: too fast"));
}

TEST(RequestChecks, LabelsAreBoundedAndPrintable) {
  google::protobuf::Map<std::string, std::string> labels;
  labels["fleet"] = "ore";
  EXPECT_TRUE(CheckLabels(labels, 0).ok());
  EXPECT_THAT(CheckLabels(labels, 64).error_message(), HasSubstr("labels: 65 labels"));
  labels["note"] = "two\nlines";
  EXPECT_THAT(CheckLabels(labels, 0).error_message(), HasSubstr("labels[note]"));
  labels.erase("note");
  labels[std::string(200, 'k')] = "v";
  EXPECT_THAT(CheckLabels(labels, 0).error_message(), HasSubstr("a key must be 1 to 128 bytes"));
  EXPECT_TRUE(HasControlCharacter("tab\there"));
  EXPECT_FALSE(HasControlCharacter("S1002 (worn, 2026)"));
}

// A JobHost with a queue of short dynamics-only cases and no storage: what the local executor
// hands over is recorded; `cancel` makes MayGoOn refuse after that many events of a job.
class FakeHost final : public JobHost {
 public:
  std::optional<std::string> NextQueued() override {
    std::lock_guard lock(mu_);
    if (queue_.empty()) return std::nullopt;  // the fake's "stopping"
    std::string id = queue_.front();
    queue_.pop_front();
    return id;
  }
  std::vector<std::string> TakeQueued(std::chrono::milliseconds) override { return {}; }
  void WakeExecutor() override {}
  bool stopping() override { return false; }
  std::optional<LocalRun> BeginLocalRun(const std::string& id) override {
    LocalRun run;
    if (auto e = api::ToCase(ShortSpec(1.0), api::BuiltinProfiles(), &run.c)) {
      ADD_FAILURE() << *e;
      return std::nullopt;
    }
    std::lock_guard lock(mu_);
    run.stored = stored_[id];
    return run;
  }
  bool MayGoOn(const std::string& id, LocalRun*) override {
    std::lock_guard lock(mu_);
    return cancel_after_.count(id) == 0 || asked_[id]++ < cancel_after_[id];
  }
  void Append(const std::string& id, v1::JobEvent event) override {
    std::lock_guard lock(mu_);
    appended_[id].push_back(std::move(event));
  }
  void SaveCheckpoint(const std::string&, v1::EngineCheckpoint) override {}
  void EndLocalRun(const std::string& id, const api::JobRunOutcome& outcome) override {
    std::lock_guard lock(mu_);
    ended_[id] = outcome;
  }
  std::chrono::milliseconds checkpoint_interval() const override { return std::chrono::hours(1); }
  void Locked(const std::function<void(LockedJobs&)>&) override { ADD_FAILURE(); }

  std::mutex mu_;
  std::deque<std::string> queue_;
  std::map<std::string, std::uint64_t> stored_;
  std::map<std::string, int> cancel_after_;
  std::map<std::string, int> asked_;
  std::map<std::string, std::vector<v1::JobEvent>> appended_;
  std::map<std::string, api::JobRunOutcome> ended_;
};

TEST(LocalExecutor, RunsEveryQueuedJobToItsEndThroughTheHost) {
  FakeHost host;
  host.queue_ = {"a", "b", "c"};
  host.stored_["b"] = 3;        // a replay: its first three events are stored already
  host.cancel_after_["c"] = 1;  // cancelled at its second progress report (t = 1 s)
  {
    LocalExecutor executor(&host, 2);
    EXPECT_EQ(executor.workers(), 2u);
    executor.Start("unused");
    executor.Stop();  // returns once the fake queue is empty and both threads are done
  }
  ASSERT_EQ(host.ended_.size(), 3u);
  EXPECT_FALSE(host.ended_["a"].cancelled);
  EXPECT_EQ(api::FinalState(host.ended_["a"]), v1::JOB_STATE_SUCCEEDED);
  ASSERT_EQ(host.ended_["a"].final_events.size(), 2u);  // the result, then the state
  EXPECT_TRUE(host.ended_["a"].final_events[0].has_result());
  // The same deterministic run: b's events are a's without the three stored ones.
  const auto& a = host.appended_["a"];
  const auto& b = host.appended_["b"];
  ASSERT_GT(a.size(), 3u);
  ASSERT_EQ(b.size(), a.size() - 3);
  for (size_t i = 0; i < b.size(); ++i) EXPECT_EQ(b[i].run_index(), a[i + 3].run_index());
  EXPECT_EQ(b.front().run_index(), 4u);
  EXPECT_TRUE(host.ended_["c"].cancelled);
  EXPECT_EQ(api::FinalState(host.ended_["c"]), v1::JOB_STATE_CANCELLED);
  EXPECT_EQ(host.appended_["c"].size(), 1u);  // its first report, then nothing
}

}  // namespace
}  // namespace wheelwear::server
