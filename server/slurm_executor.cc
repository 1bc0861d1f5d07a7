#include "server/slurm_executor.h"

#include <spdlog/spdlog.h>

#include "api/jobspec.h"
#include "server/auth.h"
#include "server/request_checks.h"
#include "sim/profile/builtin.h"

namespace wheelwear::server {
namespace {

// The job of a worker's call, once its token is checked.
grpc::Status WorkerJob(storage::Database* db, const std::string& id, const std::string& token,
                       storage::ExecutorJob* record, v1::Job* job) {
  if (grpc::Status s = AuthorizeWorker(db, id, token, record); !s.ok()) return s;
  return ToGrpcStatus(storage::JobStore(db).Get(id, job));
}

}  // namespace

void SlurmExecutor::Start(const std::string& daemon_address) {
  {
    base::MutexLock lock(&mu_);
    if (slurm_ != nullptr) return;
    SlurmOptions o = options_.slurm;
    if (o.server_address.empty()) o.server_address = daemon_address;
    o.worker_checkpoint_interval_s =
        std::chrono::duration<double>(options_.checkpoint_interval).count();
    slurm_ = std::make_unique<Slurm>(o);
    spdlog::info("executor slurm: workers run {} and report to {}", o.worker_binary.string(),
                 o.server_address);
  }
  thread_ = std::thread([this] { Dispatch(); });
}

void SlurmExecutor::Stop() {
  if (thread_.joinable()) thread_.join();
}

Slurm* SlurmExecutor::slurm() {
  base::MutexLock lock(&mu_);
  return slurm_.get();
}

bool SlurmExecutor::Adopt(const std::string& id) {
  base::MutexLock lock(&mu_);
  handed_.insert(id);
  return true;
}

bool SlurmExecutor::RunsElsewhere(LockedJobs& jobs, const std::string& id, std::string* handle) {
  {
    base::MutexLock lock(&mu_);
    if (handed_.count(id) == 0) return false;
  }
  storage::ExecutorJob record;
  if (!storage::ExecutorStore(jobs.db()).Get(id, &record).ok()) return false;
  *handle = record.external_id;
  return true;
}

void SlurmExecutor::CancelElsewhere(const std::string& id, const std::string& handle) {
  // Before Start (a restart's first instants) there is no Slurm yet: the worker then learns of
  // the cancellation from its next report.
  Slurm* s = slurm();
  std::string error;
  if (s != nullptr && !handle.empty() && !s->Cancel(handle, &error)) {
    spdlog::warn("job {}: {}", id, error);
  }
}

void SlurmExecutor::Ended(const std::string& id) {
  base::MutexLock lock(&mu_);
  handed_.erase(id);
  ended_in_slurm_.erase(id);
}

grpc::Status SlurmExecutor::StartWork(const std::string& token, const v1::StartWorkRequest& request,
                                      v1::StartWorkResponse* response) {
  grpc::Status answer;
  host_->Locked([&](LockedJobs& jobs) {
    storage::Database* const db = jobs.db();
    storage::ExecutorJob record;
    const std::string& id = request.job_id();
    v1::Job job;
    if (answer = WorkerJob(db, id, token, &record, &job); !answer.ok()) return;
    if (IsTerminal(job.state())) {
      response->set_run(false);
      response->set_reason(std::string("the job is ") + v1::JobStateName(job.state()));
      return;
    }
    // A worker starting again (Slurm requeued its task, or another attempt) numbers its events
    // afresh; it goes on from the last checkpoint an earlier one reported, else from the start.
    storage::ExecutorStore(db).SetReportedSeq(id, 0);
    if (job.state() == v1::JOB_STATE_QUEUED) jobs.ChangeState(id, v1::JOB_STATE_RUNNING, "");
    if (wheelwear::Status s = storage::JobStore(db).Get(id, &job); !s.ok()) {
      answer = ToGrpcStatus(s);
      return;
    }
    // Stored profiles travel inline: the worker has no database.
    for (const api::MutableSpecProfile& p : api::SpecProfiles(job.mutable_spec())) {
      v1::ProfileRef* ref = p.ref;
      if (ref->ref_case() != v1::ProfileRef::kName || profile::BuiltinProfile(ref->name())) {
        continue;
      }
      v1::Profile stored;
      if (wheelwear::Status s = storage::ProfileStore(db).Get(ref->name(), &stored); !s.ok()) {
        jobs.ChangeState(id, v1::JOB_STATE_FAILED, "spec: " + s.message());
        response->set_run(false);
        response->set_reason(s.message());
        return;
      }
      *ref->mutable_inline_() = stored;
    }
    response->set_run(true);
    response->set_skip_events(jobs.StoredRunEvents(id));
    // Without a readable one the worker replays from the start.
    if (!jobs.StoredCheckpoint(id, response->mutable_checkpoint())) response->clear_checkpoint();
    *response->mutable_job() = job;
  });
  return answer;
}

grpc::Status SlurmExecutor::ReportWork(const std::string& token,
                                       const v1::ReportWorkRequest& request,
                                       v1::ReportWorkResponse* response) {
  if (request.first_worker_seq() == 0) {
    return {grpc::StatusCode::INVALID_ARGUMENT, "first_worker_seq: worker events count from 1"};
  }
  grpc::Status answer;
  host_->Locked([&](LockedJobs& jobs) {
    storage::Database* const db = jobs.db();
    storage::ExecutorJob record;
    const std::string& id = request.job_id();
    v1::Job job;
    if (answer = WorkerJob(db, id, token, &record, &job); !answer.ok()) return;
    const std::uint64_t last =
        request.first_worker_seq() + static_cast<std::uint64_t>(request.events_size()) - 1;
    response->set_acknowledged_worker_seq(last);
    if (IsTerminal(job.state())) {
      response->set_cancel(true);  // cancelled (or ended) here: the worker's reports are moot
      return;
    }
    // One transaction per batch: its events and the count of those taken in commit together,
    // so a batch sent again after a lost answer is never taken in twice.
    bool ended = false;
    const wheelwear::Status s = db->Transaction("taking in the reports of " + id, [&] {
      std::uint64_t seq = request.first_worker_seq();
      for (const auto& e : request.events()) {
        const bool fresh = seq++ > record.reported_seq;
        // Only the end of the run is the worker's to say; RUNNING was set by StartWork.
        const bool own = e.event_case() != v1::JobEvent::kState || IsTerminal(e.state().state());
        if (fresh && own) {
          if (wheelwear::Status st = jobs.IngestLocked(id, e); !st.ok()) return st;
          ended = ended || (e.has_state() && IsTerminal(e.state().state()));
        }
      }
      // Behind the events it follows; a batch sent again carries the same one.
      if (request.has_checkpoint() && !ended) {
        if (wheelwear::Status c = storage::CheckpointStore(db).Put(
                id, jobs.LastSeq(id), request.checkpoint().simulated_time_s(),
                request.checkpoint().SerializeAsString());
            !c.ok()) {
          return c;
        }
      }
      return storage::ExecutorStore(db).SetReportedSeq(id, std::max(last, record.reported_seq));
    });
    jobs.Publish(s.ok());
    if (!s.ok()) {
      // The worker tries again (UNAVAILABLE), as for a busy database; meanwhile it is reported.
      if (s.code() == wheelwear::Status::Code::kFull) jobs.StorageFull(s.message());
      answer = ToGrpcStatus(s);
      return;
    }
    jobs.StorageWritable();
    response->set_cancel(jobs.CancelRequested(id));
  });
  return answer;
}

void SlurmExecutor::Dispatch() {
  while (true) {
    std::vector<std::string> take = host_->TakeQueued(options_.poll_interval);
    if (host_->stopping()) return;
    {
      base::MutexLock lock(&mu_);
      for (const auto& [id, attempt] : retry_) take.push_back(id);
    }
    if (!take.empty()) HandOver(take);
    Reconcile();
  }
}

void SlurmExecutor::HandOver(const std::vector<std::string>& ids) {
  std::vector<SlurmTask> tasks;
  host_->Locked([&](LockedJobs& jobs) {
    for (const auto& id : ids) {
      // A first hand-over, or another attempt after a worker died (the job may be RUNNING).
      int attempt = 1;
      {
        base::MutexLock lock(&mu_);
        if (const auto retry = retry_.find(id); retry != retry_.end()) {
          attempt = retry->second;
          retry_.erase(retry);
        }
      }
      v1::Job job;
      if (!storage::JobStore(jobs.db()).Get(id, &job).ok() || IsTerminal(job.state()) ||
          (attempt == 1 && job.state() != v1::JOB_STATE_QUEUED)) {
        continue;
      }
      // A new token: the worker of an earlier attempt, should it still run, is refused.
      SlurmTask t{id, NewToken()};
      if (wheelwear::Status s =
              storage::ExecutorStore(jobs.db()).Put(id, "slurm", t.token, NowMs(), attempt);
          !s.ok()) {
        jobs.ChangeState(id, v1::JOB_STATE_FAILED, s.message());
        continue;
      }
      tasks.push_back(std::move(t));
    }
  });
  if (tasks.empty()) return;
  std::vector<std::string> slurm_ids;
  std::string error;
  Slurm* const s = slurm();
  const bool ok = s->Submit(tasks, &slurm_ids, &error);
  std::vector<std::string> to_cancel;
  host_->Locked([&](LockedJobs& jobs) {
    for (size_t i = 0; i < tasks.size(); ++i) {
      const std::string& id = tasks[i].job_id;
      v1::Job job;
      if (!storage::JobStore(jobs.db()).Get(id, &job).ok()) continue;
      if (!ok) {
        if (!IsTerminal(job.state())) jobs.ChangeState(id, v1::JOB_STATE_FAILED, error);
        continue;
      }
      storage::ExecutorStore(jobs.db()).SetExternalId(id, slurm_ids[i]);
      if (IsTerminal(job.state())) {
        to_cancel.push_back(slurm_ids[i]);  // cancelled while sbatch ran
        continue;
      }
      {
        base::MutexLock lock(&mu_);
        handed_.insert(id);
      }
      spdlog::info("job {} handed to Slurm as {}", id, slurm_ids[i]);
    }
  });
  for (const auto& sid : to_cancel) {
    if (!s->Cancel(sid, &error)) spdlog::warn("{}", error);
  }
}

void SlurmExecutor::Reconcile() {
  std::set<std::string> handed;
  {
    base::MutexLock lock(&mu_);
    handed = handed_;
  }
  if (handed.empty()) return;
  std::map<std::string, SlurmJobStatus> known;
  std::string error;
  if (!slurm()->Query(&known, &error)) {
    spdlog::warn("{}; retrying", error);
    return;
  }
  // A worker reports the end of its job before it exits; give that report a moment to arrive
  // before taking Slurm's word that the worker ended without one.
  constexpr auto kGrace = std::chrono::seconds(3);
  constexpr std::int64_t kUnknownAfterMs = 15000;
  const auto now = std::chrono::steady_clock::now();
  host_->Locked([&](LockedJobs& jobs) {
    for (const auto& id : handed) {
      storage::ExecutorJob record;
      v1::Job job;
      if (!storage::ExecutorStore(jobs.db()).Get(id, &record).ok() ||
          !storage::JobStore(jobs.db()).Get(id, &job).ok() || IsTerminal(job.state())) {
        Ended(id);
        continue;
      }
      const auto it = known.find(record.external_id);
      std::string what;
      if (it == known.end()) {
        if (NowMs() - record.submitted_at_ms < kUnknownAfterMs) continue;
        what = "Slurm no longer knows its job " + record.external_id;
      } else if (Slurm::Ended(it->second.state)) {
        what = "its Slurm job " + record.external_id + " ended " + it->second.state +
               " (exit code " + it->second.exit_code + ", reason " + it->second.reason + ")";
      } else {
        base::MutexLock lock(&mu_);
        ended_in_slurm_.erase(id);
        continue;
      }
      {
        base::MutexLock lock(&mu_);
        const auto first = ended_in_slurm_.emplace(id, now).first->second;
        if (now - first < kGrace) continue;
        ended_in_slurm_.erase(id);
      }
      if (it != known.end() && it->second.state == "CANCELLED") {
        jobs.ChangeState(id, v1::JOB_STATE_CANCELLED,
                         "cancelled in Slurm (job " + record.external_id + ")");
      } else if (record.attempt < options_.max_attempts) {
        // Run it again: the new worker replays the run, skipping the events already stored.
        {
          base::MutexLock lock(&mu_);
          handed_.erase(id);
          retry_[id] = record.attempt + 1;
        }
        jobs.ChangeState(id, job.state(),
                         "the worker stopped before the job ended: " + what +
                             "; running it again (attempt " + std::to_string(record.attempt + 1) +
                             " of " + std::to_string(options_.max_attempts) + ")");
        host_->WakeExecutor();
      } else {
        jobs.ChangeState(id, v1::JOB_STATE_FAILED,
                         "the worker stopped before the job ended: " + what);
      }
    }
  });
}

}  // namespace wheelwear::server
