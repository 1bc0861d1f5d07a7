#include <spdlog/spdlog.h>

#include "api/engine.h"
#include "api/jobspec.h"
#include "server/job_manager.h"
#include "storage/stores.h"

namespace wheelwear::server {

// --- JobHost: what the executors take from the lifecycle.

std::optional<std::string> JobManager::NextQueued() {
  std::unique_lock lock(mu_);
  work_cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
  if (stopping_) return std::nullopt;
  std::string id = std::move(queue_.front());
  queue_.pop_front();
  return id;
}

std::vector<std::string> JobManager::TakeQueued(std::chrono::milliseconds wait) {
  std::unique_lock lock(mu_);
  work_cv_.wait_for(lock, wait, [this] { return stopping_ || !queue_.empty(); });
  if (stopping_) return {};
  std::vector<std::string> taken(queue_.begin(), queue_.end());
  queue_.clear();
  return taken;
}

void JobManager::WakeExecutor() { work_cv_.notify_all(); }

bool JobManager::stopping() {
  std::lock_guard lock(mu_);
  return stopping_;
}

std::optional<LocalRun> JobManager::BeginLocalRun(const std::string& id) {
  LocalRun run;
  v1::Job job;
  bool replay = false;
  // Runnable: queued, or interrupted and to be replayed.
  auto runnable = [&] {
    return job.state() == v1::JOB_STATE_QUEUED || (replay && job.state() == v1::JOB_STATE_RUNNING);
  };
  {
    std::lock_guard lock(mu_);
    if (auto it = replay_.find(id); it != replay_.end()) {
      replay = true;
      run.stored = it->second;
      replay_.erase(it);
    }
    if (!storage::JobStore(db_).Get(id, &job).ok() || !runnable()) return std::nullopt;
  }
  // Read without the lock: validating a spec smooths its profiles.
  const std::optional<std::string> invalid = api::ToCase(job.spec(), Profiles(), &run.c);
  std::lock_guard lock(mu_);
  // Cancelled (or deleted) while its spec was being read: a queued job's cancellation is final.
  if (!storage::JobStore(db_).Get(id, &job).ok() || !runnable()) return std::nullopt;
  if (cancel_requested_.count(id) != 0) return std::nullopt;
  // The daemon is stopping: the job stays as it is (queued, or running to be resumed).
  if (stopping_) return std::nullopt;
  // The count of cancellations and shutdowns when the run starts, read under the lock that
  // orders them: one that comes later changes it, and the run sees that at its next report.
  run.interrupts = interrupts_.load();
  if (invalid) {
    ChangeState(id, v1::JOB_STATE_FAILED, *invalid);
    return std::nullopt;
  }
  std::string how;
  if (replay) {
    v1::EngineCheckpoint cp;
    api::EngineState parsed;
    if (StoredCheckpoint(id, &cp) && api::CheckpointFromProto(cp, run.c, &parsed)) {
      run.resume = std::move(parsed);
      run.resume_run_index = cp.run_index();
      how = "resumed after the daemon stopped: going on from its checkpoint at " +
            api::CheckpointPlace(cp);
    } else {
      how =
          "resumed after the daemon stopped: replaying the run from its start, skipping its "
          "first " +
          std::to_string(run.stored) + " progress, snapshot and history events";
    }
  }
  ChangeState(id, v1::JOB_STATE_RUNNING, how);
  return run;
}

bool JobManager::MayGoOn(const std::string& id, LocalRun* run) {
  if (interrupts_.load() == run->interrupts) return true;  // the common case, without the lock
  std::lock_guard lock(mu_);
  run->interrupts = interrupts_.load();
  if (cancel_requested_.count(id) != 0 || storage_failed_.count(id) != 0) return false;
  // Stopped by the daemon's shutdown: the run's events go on being stored up to its next
  // progress report, where it stops with a checkpoint.
  run->shutting_down = stopping_;
  return true;
}

void JobManager::Append(const std::string& id, v1::JobEvent event) {
  writer_->Append(id, std::move(event));
}

void JobManager::SaveCheckpoint(const std::string& id, v1::EngineCheckpoint checkpoint) {
  writer_->Append(id, std::make_shared<const v1::EngineCheckpoint>(std::move(checkpoint)));
}

void JobManager::EndLocalRun(const std::string& id, const api::JobRunOutcome& outcome) {
  {
    std::lock_guard lock(mu_);
    if (outcome.cancelled && stopping_ && cancel_requested_.count(id) == 0) {
      // Interrupted by the daemon's shutdown, not by a user: the job stays RUNNING in the
      // database and the next start goes on from its last checkpoint, as after a crash.
      spdlog::info("job {} interrupted by shutdown", id);
      return;
    }
  }
  // Behind the run's events, and stored before the worker takes another job. (Of a job failed
  // for want of space, Write stores the end as that failure.)
  std::uint64_t ticket = 0;
  for (const auto& e : outcome.final_events) ticket = writer_->Append(id, e);
  writer_->WaitCommitted(ticket);
}

void JobManager::Locked(const std::function<void(LockedJobs&)>& body) {
  std::lock_guard lock(mu_);
  body(*this);
}

// --- LockedJobs: the same, with mu_ held.

std::uint64_t JobManager::LastSeq(const std::string& id) { return last_seq_[id]; }

bool JobManager::CancelRequested(const std::string& id) {
  return cancel_requested_.count(id) != 0 || storage_failed_.count(id) != 0;
}

void JobManager::StorageWritable() {
  if (storage_fault_) ClearStorageFault();
}

}  // namespace wheelwear::server
