// Where jobs run. The job lifecycle (job_manager.h) owns the queue, the states and storage; an
// executor takes queued jobs from it and runs them somewhere, handing their events back through
// the JobHost it is given. One is chosen at start (--executor): LocalExecutor runs jobs on
// threads of the daemon, SlurmExecutor as sbatch array tasks whose workers report over gRPC.
//
// Locking: the lifecycle's lock may be held when it calls an executor (which then takes only
// its own lock); an executor never calls the lifecycle while holding its own lock.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <grpcpp/support/status.h>

#include "api/engine.h"
#include "server/grpc_status.h"
#include "server/job_state.h"
#include "sim/simulation/simulation.h"
#include "storage/database.h"
#include "storage/stores.h"
#include "wheelwear/v1/job.pb.h"
#include "wheelwear/v1/service.pb.h"

namespace wheelwear::server {

enum class ExecutorKind { kLocal, kSlurm };
// "local", "slurm"; nullopt for another name.
std::optional<ExecutorKind> ExecutorKindFromName(std::string_view name);
const char* ExecutorKindName(ExecutorKind kind);

// A local run as the lifecycle prepares it (BeginLocalRun).
struct LocalRun {
  simulation::Case c;
  // run_index of the last event already stored: a replay after a crash makes them again and
  // they are not stored twice.
  std::uint64_t stored = 0;
  std::optional<api::EngineState> resume;  // a replay's checkpoint, when it has one
  std::uint64_t resume_run_index = 0;
  std::uint64_t interrupts = 0;  // the lifecycle's count of interruptions the run has seen
  bool shutting_down = false;    // the daemon is stopping: the run checkpoints and stops
};

// The lifecycle as an executor may change it with the lifecycle's lock held (JobHost::Locked).
class LockedJobs {
 public:
  virtual storage::Database* db() = 0;
  // A state event, stored and published.
  virtual void ChangeState(const std::string& id, v1::JobState state,
                           const std::string& reason) = 0;
  // One event of a running job, stored with what it carries inside the caller's transaction;
  // then Publish(committed) once it has ended.
  virtual wheelwear::Status IngestLocked(const std::string& id, const v1::JobEvent& event) = 0;
  virtual void Publish(bool committed) = 0;
  virtual std::uint64_t LastSeq(const std::string& id) = 0;
  // The last run_index of a job's stored progress, snapshot and history events.
  virtual std::uint64_t StoredRunEvents(const std::string& id) = 0;
  // The job's stored checkpoint, if it has a readable one.
  virtual bool StoredCheckpoint(const std::string& id, v1::EngineCheckpoint* cp) = 0;
  // Its run is to stop: cancelled, or failed for want of space or past its quota.
  virtual bool CancelRequested(const std::string& id) = 0;
  // A write that failed for want of space, or one that succeeded: status and health follow.
  virtual void StorageFull(const std::string& message) = 0;
  virtual void StorageWritable() = 0;

  virtual ~LockedJobs() = default;
};

// What an executor needs of the lifecycle.
class JobHost {
 public:
  // The next queued job, waiting for one; nullopt once the daemon stops.
  virtual std::optional<std::string> NextQueued() = 0;
  // Every queued job, waiting up to `wait` for one (or for WakeExecutor); empty when none came.
  virtual std::vector<std::string> TakeQueued(std::chrono::milliseconds wait) = 0;
  virtual void WakeExecutor() = 0;
  virtual bool stopping() = 0;

  // A local run: prepared (nullopt when the job is not to run: cancelled, deleted, the daemon
  // stopping, or its spec invalid, which fails it), asked at each event whether it may go on,
  // its events and checkpoints handed over, and its end.
  virtual std::optional<LocalRun> BeginLocalRun(const std::string& id) = 0;
  virtual bool MayGoOn(const std::string& id, LocalRun* run) = 0;
  virtual void Append(const std::string& id, v1::JobEvent event) = 0;
  virtual void SaveCheckpoint(const std::string& id, v1::EngineCheckpoint checkpoint) = 0;
  virtual void EndLocalRun(const std::string& id, const api::JobRunOutcome& outcome) = 0;
  virtual std::chrono::milliseconds checkpoint_interval() const = 0;

  // Runs `body` with the lifecycle's lock held (for executors that keep records in storage).
  virtual void Locked(const std::function<void(LockedJobs&)>& body) = 0;

  virtual ~JobHost() = default;
};

class Executor {
 public:
  virtual ~Executor() = default;
  virtual ExecutorKind kind() const = 0;
  // Starts taking jobs; workers elsewhere report to `daemon_address`.
  virtual void Start(const std::string& daemon_address) = 0;
  // Stops taking jobs and waits for its threads (the lifecycle has told running jobs to stop).
  virtual void Stop() = 0;
  virtual std::uint32_t workers() const = 0;

  // At start-up, a job that this executor had taken before the restart (its record names an
  // external id): true when it follows the job again where it is.
  virtual bool Adopt(const std::string& /*id*/) { return false; }
  // A running job cancelled here: true when it runs elsewhere, so that it ends here and now and
  // CancelElsewhere is to tell the place it runs (`handle`); false when its run stops itself at
  // its next report.
  virtual bool RunsElsewhere(LockedJobs& /*jobs*/, const std::string& /*id*/,
                             std::string* /*handle*/) {
    return false;
  }
  // Called without the lifecycle's lock.
  virtual void CancelElsewhere(const std::string& /*id*/, const std::string& /*handle*/) {}
  // A job ended (the lifecycle's lock held).
  virtual void Ended(const std::string& /*id*/) {}

  // The worker protocol of executors whose workers report over gRPC (`token` from the call).
  virtual grpc::Status StartWork(const std::string& token, const v1::StartWorkRequest& request,
                                 v1::StartWorkResponse* response);
  virtual grpc::Status ReportWork(const std::string& token, const v1::ReportWorkRequest& request,
                                  v1::ReportWorkResponse* response);
};

// The token check of the worker protocol: the same answer for an unknown job and a wrong token.
grpc::Status AuthorizeWorker(storage::Database* db, const std::string& job_id,
                             const std::string& token, storage::ExecutorJob* record);

}  // namespace wheelwear::server
