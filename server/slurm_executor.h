// The Slurm executor: every queued job goes to Slurm as an array task running `wheelweard
// worker`, which fetches its job (StartWork) and reports its events (ReportWork) over gRPC with
// a token of its own; the daemon stays the only writer of the database. One thread hands jobs
// over and follows them in Slurm, settling those whose worker died before reporting the end
// (run again up to max_attempts, else failed with the reason).
#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "base/thread_annotations.h"
#include "server/executor.h"
#include "server/slurm.h"

namespace wheelwear::server {

struct SlurmExecutorOptions {
  SlurmOptions slurm;
  std::chrono::milliseconds poll_interval{1000};
  int max_attempts = 1;
  std::chrono::milliseconds checkpoint_interval{10000};  // of the workers
};

class SlurmExecutor final : public Executor {
 public:
  SlurmExecutor(JobHost* host, SlurmExecutorOptions options)
      : host_(host), options_(std::move(options)) {}
  ~SlurmExecutor() override { Stop(); }
  SlurmExecutor(const SlurmExecutor&) = delete;
  SlurmExecutor& operator=(const SlurmExecutor&) = delete;

  ExecutorKind kind() const override { return ExecutorKind::kSlurm; }
  void Start(const std::string& daemon_address) override TSA_EXCLUDES(mu_);
  void Stop() override;
  std::uint32_t workers() const override { return 0; }

  bool Adopt(const std::string& id) override TSA_EXCLUDES(mu_);
  bool RunsElsewhere(LockedJobs& jobs, const std::string& id, std::string* handle) override
      TSA_EXCLUDES(mu_);
  void CancelElsewhere(const std::string& id, const std::string& handle) override TSA_EXCLUDES(mu_);
  void Ended(const std::string& id) override TSA_EXCLUDES(mu_);

  grpc::Status StartWork(const std::string& token, const v1::StartWorkRequest& request,
                         v1::StartWorkResponse* response) override;
  grpc::Status ReportWork(const std::string& token, const v1::ReportWorkRequest& request,
                          v1::ReportWorkResponse* response) override;

 private:
  // The loop: hand queued jobs over, follow them, settle those whose worker died.
  void Dispatch() TSA_EXCLUDES(mu_);
  void HandOver(const std::vector<std::string>& ids) TSA_EXCLUDES(mu_);
  void Reconcile() TSA_EXCLUDES(mu_);
  Slurm* slurm() TSA_EXCLUDES(mu_);

  JobHost* const host_;
  const SlurmExecutorOptions options_;
  base::Mutex mu_;
  std::unique_ptr<Slurm> slurm_ TSA_GUARDED_BY(mu_);  // made by Start, with the workers' address
  // Jobs handed over and not ended, jobs to hand over again with their next attempt, and when
  // each job was first seen ended in Slurm while not ended here (its worker died before
  // reporting the end).
  std::set<std::string> handed_ TSA_GUARDED_BY(mu_);
  std::map<std::string, int> retry_ TSA_GUARDED_BY(mu_);
  std::map<std::string, std::chrono::steady_clock::time_point> ended_in_slurm_ TSA_GUARDED_BY(mu_);
  std::thread thread_;  // started and joined by the daemon's own thread
};

}  // namespace wheelwear::server
