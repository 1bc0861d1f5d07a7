// The daemon's jobs: validation and queueing, a pool of workers running the simulation, every
// event persisted before watchers are told of it, and the reads the API serves. One SQLite
// connection, used under one mutex (the daemon is the only writer). The events of
// local runs reach it through one batching writer (storage/event_writer.h), so a run never waits
// for the disk or for the mutex unless the writer's queue is full.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <grpcpp/support/status.h>

#include "api/jobspec.h"
#include "server/event_hub.h"
#include "server/executor.h"
#include "server/slurm.h"
#include "storage/database.h"
#include "storage/event_writer.h"
#include "storage/stores.h"
#include "wheelwear/v1/job.pb.h"
#include "wheelwear/v1/service.pb.h"

namespace wheelwear::server {

struct JobManagerOptions {
  int workers = 2;
  size_t max_queue = 1000;
  size_t max_sweep_jobs = 1000;
  size_t max_profile_points = 20000;    // in an upload or an inline profile
  double max_simulated_time_s = 3600;   // of one job
  size_t max_message_bytes = 16 << 20;  // enforced by the gRPC server; reported here
  // kLocal: the pool of `workers` threads; kSlurm: every job goes to Slurm as an array task.
  ExecutorKind executor = ExecutorKind::kLocal;
  SlurmOptions slurm;
  std::chrono::milliseconds slurm_poll_interval{1000};
  // Runs of a job on Slurm at most: a worker that dies (node failure, killed, time limit) is
  // run again until then, else its job fails with the reason.
  int slurm_max_attempts = 1;
  // The bound of the writer of local runs' events, and its policy when full: event_writer.h.
  storage::EventWriterOptions writer;
  // Wall-clock time between two checkpoints of a local run's engine (0: at every progress
  // report); a run resumed after a crash goes on from its last one.
  std::chrono::milliseconds checkpoint_interval{10000};
  // How long the events of running jobs wait for space on a full disk (or database quota)
  // before their jobs fail with the reason.
  std::chrono::milliseconds storage_full_timeout{600000};
  // What one job may store, in bytes (0: no quota): a job past it fails with the reason.
  std::uint64_t max_job_bytes = 0;
  // The database's cap in force (0: none), reported in the status.
  std::uint64_t max_database_bytes = 0;
};

// The job lifecycle: the queue, the states and their transitions, replay and resume after a
// restart, storage, and the reads the API serves. The events go to watchers through the
// EventHub; jobs run in the Executor chosen at start, which reaches the lifecycle through the
// JobHost and LockedJobs faces (executor.h).
class JobManager final : private JobHost, private LockedJobs {
 public:
  // `reader` is a second connection to the same database for the read-only calls
  // (jobs, results, histories, profiles): in WAL mode they then wait neither for the writer's
  // commits nor for the manager's mutex.
  JobManager(storage::Database* db, const JobManagerOptions& options, storage::Database* reader);
  ~JobManager();
  JobManager(const JobManager&) = delete;
  JobManager& operator=(const JobManager&) = delete;

  // Starts the workers (or the Slurm dispatcher, whose workers report to `daemon_address` unless
  // the Slurm options name another address). Jobs submitted before wait in the queue.
  // `on_storage_health`, when set, is told when the database becomes unwritable for want of
  // space (false) and writable again (true); it is called with the manager's lock held and must
  // not call back into the manager.
  void Start(const std::string& daemon_address,
             std::function<void(bool writable)> on_storage_health = nullptr);

  grpc::Status Submit(const v1::SubmitJobRequest& request, v1::Job* job);
  grpc::Status Get(const std::string& job_id, v1::Job* job);
  grpc::Status List(const v1::ListJobsRequest& request, v1::ListJobsResponse* response);
  grpc::Status Cancel(const std::string& job_id, v1::Job* job);
  grpc::Status Result(const std::string& job_id, v1::Result* result);
  grpc::Status History(const v1::GetWearHistoryRequest& request, v1::WearHistory* history);
  // The decimated time history of a run, in the chunks it came in (FAILED_PRECONDITION before
  // the run has ended).
  grpc::Status TimeHistory(const std::string& job_id, std::vector<v1::HistoryChunk>* chunks);
  // A wear run's depth along each wheel's profile, in the stretches it came in
  // (FAILED_PRECONDITION before the run has ended, and for a run without wear).
  grpc::Status WearDepth(const std::string& job_id, std::vector<v1::WearDepth>* depths);
  // Events after `after_seq`, waiting up to `wait` for some; `ended` when the job has ended and
  // every event of it has been returned. `light`: snapshots without their points.
  // The events are shared, not copied: a watcher holds the lock only to take pointers.
  using EventPtr = EventHub::EventPtr;
  grpc::Status Events(const std::string& job_id, std::uint64_t after_seq,
                      std::chrono::milliseconds wait, bool light, std::vector<EventPtr>* events,
                      bool* ended);
  // Removes an ended job with its events, snapshots and result (FAILED_PRECONDITION while it runs).
  grpc::Status Delete(const std::string& job_id);

  // Stored profiles. Uploads are validated as profile files are; names of built-ins are taken;
  // a profile a queued or running job names cannot be replaced or deleted.
  grpc::Status UploadProfile(const v1::UploadProfileRequest& request, v1::Profile* stored);
  grpc::Status GetProfile(const std::string& name, v1::Profile* profile);
  grpc::Status ListProfiles(const v1::ListProfilesRequest& request,
                            v1::ListProfilesResponse* response);
  grpc::Status DeleteProfile(const std::string& name);

  // A sweep: one job per combination of the parameters' values, all created at once.
  grpc::Status SubmitSweep(const v1::SubmitSweepRequest& request, v1::Sweep* sweep);
  grpc::Status GetSweep(const std::string& sweep_id, v1::Sweep* sweep);

  // The worker protocol of executors other than local; `token` is the bearer token of the call.
  grpc::Status StartWork(const std::string& token, const v1::StartWorkRequest& request,
                         v1::StartWorkResponse* response);
  grpc::Status ReportWork(const std::string& token, const v1::ReportWorkRequest& request,
                          v1::ReportWorkResponse* response);

  // Profiles by name: built-ins, then stored ones. Call without mu_ held.
  api::ProfileLookup Profiles();

  // Stops taking jobs, asks running ones to stop, waits for the workers.
  void Shutdown();

  grpc::Status Status(v1::ServerStatus* status);

  // The recent events and their watchers (WatchJob's reactors subscribe to it).
  EventHub* hub() { return &hub_; }

  // The size of one gRPC message at most (the server's limit, reported in words by the calls).
  size_t max_message_bytes() const { return options_.max_message_bytes; }

 private:
  // JobHost (executor.h).
  std::optional<std::string> NextQueued() override;
  std::vector<std::string> TakeQueued(std::chrono::milliseconds wait) override;
  void WakeExecutor() override;
  bool stopping() override;
  std::optional<LocalRun> BeginLocalRun(const std::string& id) override;
  bool MayGoOn(const std::string& id, LocalRun* run) override;
  void Append(const std::string& id, v1::JobEvent event) override;
  void SaveCheckpoint(const std::string& id, v1::EngineCheckpoint checkpoint) override;
  void EndLocalRun(const std::string& id, const api::JobRunOutcome& outcome) override;
  std::chrono::milliseconds checkpoint_interval() const override {
    return options_.checkpoint_interval;
  }
  void Locked(const std::function<void(LockedJobs&)>& body) override;
  // LockedJobs (executor.h), called with mu_ held; ChangeState, IngestLocked, Publish,
  // StoredRunEvents and StoredCheckpoint are below.
  storage::Database* db() override { return db_; }
  std::uint64_t LastSeq(const std::string& id) override;
  bool CancelRequested(const std::string& id) override;
  void StorageFull(const std::string& message) override { NoteStorageFull(message); }
  void StorageWritable() override;

  // An ended run's stored events of one type (history, wear_depth); FAILED_PRECONDITION naming
  // `what` and `when` if it has none.
  grpc::Status RunEventsOfType(const std::string& job_id, const std::string& type,
                               const std::string& what, const std::string& when,
                               std::vector<v1::JobEvent>* events);
  // Writes a batch of local runs' events in one transaction (the writer's commit).
  void Write(std::vector<storage::EventWriter::Item>* batch);
  // Appends one event of a job (its seq assigned here) and wakes the watchers.
  wheelwear::Status Emit(const std::string& job_id, v1::JobEvent event);
  // After a transaction that emitted events: committed, they join the recent events; rolled
  // back, they are dropped and their jobs' sequence numbers read again from storage.
  void Publish(bool committed) override;
  // Takes in one event of a running job, storing what it carries (progress, snapshot, result,
  // state), then emits it. Called with mu_ held.
  wheelwear::Status Ingest(const std::string& job_id, const v1::JobEvent& event);
  // The same, inside the caller's transaction.
  wheelwear::Status IngestLocked(const std::string& job_id, const v1::JobEvent& event) override;
  // A full disk: noted (status, health, the log once per 30 s) and cleared at the next commit.
  // Called with mu_ held.
  void NoteStorageFull(const std::string& message);
  void ClearStorageFault();
  // Marks the jobs of a batch that cannot be written to fail with the reason. Called with mu_
  // held.
  void FailForStorage(const std::vector<storage::EventWriter::Item>& batch);
  // Marks a job that has stored more than options_.max_job_bytes to fail with the reason.
  // Called with mu_ held.
  void CheckJobQuota(const std::string& id);
  // Of a job marked failed in storage_failed_: false for an event not to store, and its end
  // turned into that failure. True for every event of other jobs. Called with mu_ held.
  bool KeepOfFailed(const std::string& id, v1::JobEvent* event) const;
  // The last run_index of a job's stored progress, snapshot and history events: what a replay
  // skips.
  std::uint64_t StoredRunEvents(const std::string& job_id) override;
  // The job's stored checkpoint, if it has a readable one. Called with mu_ held.
  bool StoredCheckpoint(const std::string& job_id, v1::EngineCheckpoint* cp) override;
  // Moves a job to `state` with `reason` (a state event, ingested). Called with mu_ held.
  void ChangeState(const std::string& job_id, v1::JobState state,
                   const std::string& reason) override;
  grpc::Status GetSweepLocked(const std::string& sweep_id, v1::Sweep* sweep);
  // RESOURCE_EXHAUSTED while the database is full: new jobs would only wait behind the held
  // ones. Called with mu_ held.
  grpc::Status RefuseWhileFull() const;
  // The daemon's own limits on a spec (beyond its validity): INVALID_ARGUMENT naming the field.
  grpc::Status CheckLimits(const v1::JobSpec& spec, const std::string& field) const;

  // The queued or running job naming profile `name`, if any. Called with mu_ held.
  std::optional<std::string> JobUsingProfile(const std::string& name);

  // The connection and lock of a read-only call, for the life of this guard.
  class Reading {
   public:
    explicit Reading(JobManager* m);
    storage::Database* db() const { return db_; }

   private:
    std::lock_guard<std::mutex> lock_;
    storage::Database* db_;
  };

  storage::Database* db_;
  storage::Database* reader_;
  std::mutex read_mu_;  // guards every use of reader_
  JobManagerOptions options_;
  std::mutex mu_;  // guards everything below and every use of db_
  std::condition_variable work_cv_;
  std::deque<std::string> queue_;
  std::set<std::string> cancel_requested_;
  // Counts cancellations and the shutdown, so that a run sees one without taking mu_.
  std::atomic<std::uint64_t> interrupts_{0};
  std::map<std::string, std::uint64_t> last_seq_;
  // The recent events of running jobs and their watchers (its own lock).
  EventHub hub_;
  // Interrupted local jobs to replay, with the number of their run's events already stored.
  std::map<std::string, std::uint64_t> replay_;
  bool stopping_ = false;
  bool started_executor_ = false;
  // Where jobs run (made first, stopped by Shutdown before the writer).
  std::unique_ptr<Executor> executor_;
  // The database cannot be written for want of space: since when, and why.
  std::optional<std::string> storage_fault_;
  std::chrono::steady_clock::time_point storage_fault_since_;
  std::chrono::steady_clock::time_point storage_fault_logged_;
  // Jobs failed for want of space or past their quota, with the reason, until their FAILED
  // state is stored.
  std::map<std::string, std::string> storage_failed_;
  std::function<void(bool)> on_storage_health_;  // set by Start
  // Throughput: jobs ended in the last 10 minutes, with their simulated time.
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
  std::deque<std::pair<std::chrono::steady_clock::time_point, double>> ended_;
  // Last, so that it is made after and stopped before everything its commits use.
  std::unique_ptr<storage::EventWriter> writer_;
};

}  // namespace wheelwear::server
