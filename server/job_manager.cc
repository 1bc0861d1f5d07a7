#include "server/job_manager.h"

#include <algorithm>

#include <google/protobuf/util/message_differencer.h>
#include <google/protobuf/util/time_util.h>
#include <spdlog/spdlog.h>

#include "api/jobspec.h"
#include "server/local_executor.h"
#include "server/request_checks.h"
#include "server/slurm_executor.h"
#include "server/sweep_expansion.h"
#include "sim/profile/builtin.h"
#include "storage/stores.h"

// The lifecycle: recovery at start, submission, cancellation, deletion, sweeps and status.
// Its storing of events is in job_events.cc, what executors take from it in job_host.cc, and
// the read-only calls and stored profiles in job_reads.cc.
namespace wheelwear::server {

JobManager::JobManager(storage::Database* db, const JobManagerOptions& options,
                       storage::Database* reader)
    : db_(db), reader_(reader), options_(options) {
  if (options_.executor == ExecutorKind::kSlurm) {
    SlurmExecutorOptions slurm;
    slurm.slurm = options_.slurm;
    slurm.poll_interval = options_.slurm_poll_interval;
    slurm.max_attempts = options_.slurm_max_attempts;
    slurm.checkpoint_interval = options_.checkpoint_interval;
    executor_ = std::make_unique<SlurmExecutor>(static_cast<JobHost*>(this), std::move(slurm));
  } else {
    executor_ = std::make_unique<LocalExecutor>(static_cast<JobHost*>(this), options_.workers);
  }
  // Jobs left by an earlier run. Queued ones are queued again. Those handed to Slurm are followed
  // again where they are (their workers retry their reports until the daemon is back). Those a
  // local worker was running are replayed (below).
  storage::JobStore jobs(db_);
  for (v1::JobState state : {v1::JOB_STATE_QUEUED, v1::JOB_STATE_RUNNING}) {
    storage::JobFilter f;
    f.state = state;
    f.limit = 100000;
    std::vector<v1::Job> found;
    jobs.List(f, &found);
    for (const auto& j : found) {
      std::uint64_t seq = 0;
      storage::EventLog(db_).LastSeq(j.job_id(), &seq);
      last_seq_[j.job_id()] = seq;
      storage::ExecutorJob record;
      const bool handed =
          storage::ExecutorStore(db_).Get(j.job_id(), &record).ok() && !record.external_id.empty();
      if (handed && executor_->Adopt(j.job_id())) {
        continue;  // followed where it runs
      }
      if (state == v1::JOB_STATE_QUEUED) {
        queue_.push_back(j.job_id());
      } else if (!handed && executor_->kind() == ExecutorKind::kLocal) {
        // Interrupted (a crash, kill -9, or a stop): run again, ahead of the queue. The run is
        // deterministic, so replaying it reproduces the events already stored, which are
        // skipped, and then goes on to the same end as an uninterrupted run.
        replay_[j.job_id()] = StoredRunEvents(j.job_id());
        queue_.push_front(j.job_id());
      } else {
        ChangeState(j.job_id(), v1::JOB_STATE_FAILED,
                    "the daemon restarted with an executor other than the one running the job");
      }
    }
  }
  writer_ = std::make_unique<storage::EventWriter>(
      [this](std::vector<storage::EventWriter::Item>* batch) { Write(batch); }, options.writer);
}

void JobManager::Start(const std::string& daemon_address,
                       std::function<void(bool writable)> on_storage_health) {
  {
    std::lock_guard lock(mu_);
    if (started_executor_ || stopping_) return;
    started_executor_ = true;
    on_storage_health_ = std::move(on_storage_health);
  }
  executor_->Start(daemon_address);
}

JobManager::~JobManager() { Shutdown(); }

// Never the manager's own lock: a watcher woken on the writer's thread (which holds it) reads
// through here.
JobManager::Reading::Reading(JobManager* m) : lock_(m->read_mu_), db_(m->reader_) {}

// Profiles by name: built-in ones first, then those uploaded to the database. Takes mu_ for the
// database read only, so validating a spec (which smooths profiles) holds nobody up; callers must
// not hold mu_.
api::ProfileLookup JobManager::Profiles() {
  return [this](const std::string& name,
                profile::ProfileKind kind) -> std::optional<profile::Profile> {
    if (auto p = profile::BuiltinProfile(name)) return p;
    v1::Profile stored;
    {
      const Reading reading(this);
      if (!storage::ProfileStore(reading.db()).Get(name, &stored).ok()) return std::nullopt;
    }
    return api::ProfileFromProto(stored, kind);
  };
}

void JobManager::Shutdown() {
  {
    std::lock_guard lock(mu_);
    if (stopping_) return;
    stopping_ = true;
    ++interrupts_;
  }
  work_cv_.notify_all();
  hub_.Close();
  executor_->Stop();
  // The events interrupted runs made are written, so that their replays skip them.
  writer_->Stop();
}

grpc::Status JobManager::CheckLimits(const v1::JobSpec& spec, const std::string& field) const {
  if (spec.simulated_time_s() > options_.max_simulated_time_s) {
    return {grpc::StatusCode::INVALID_ARGUMENT,
            field + "simulated_time_s: more than this daemon's limit of " +
                std::to_string(options_.max_simulated_time_s) + " s (--max-simulated-time-s; got " +
                std::to_string(spec.simulated_time_s()) + ")"};
  }
  for (const api::SpecProfile& p : api::SpecProfiles(spec)) {
    const v1::ProfileRef* ref = p.ref;
    if (ref->ref_case() == v1::ProfileRef::kInline &&
        static_cast<size_t>(ref->inline_().y_m_size()) > options_.max_profile_points) {
      return {grpc::StatusCode::INVALID_ARGUMENT,
              field + p.field + ".inline.y_m: " + std::to_string(ref->inline_().y_m_size()) +
                  " points, more than this daemon's limit of " +
                  std::to_string(options_.max_profile_points) + " (--max-profile-points)"};
    }
  }
  return grpc::Status::OK;
}

grpc::Status JobManager::Submit(const v1::SubmitJobRequest& request, v1::Job* job) {
  if (grpc::Status s = CheckLimits(request.spec(), "spec."); !s.ok()) return s;
  if (grpc::Status s = CheckLabels(request.labels(), 0); !s.ok()) return s;
  // Validate the whole spec before accepting it; profiles by name may be built-in or stored.
  simulation::Case c;
  if (auto error = api::ToCase(request.spec(), Profiles(), &c)) {
    return {grpc::StatusCode::INVALID_ARGUMENT, "spec." + *error};
  }
  std::lock_guard lock(mu_);
  if (stopping_) return {grpc::StatusCode::UNAVAILABLE, "the daemon is shutting down"};
  if (grpc::Status s = RefuseWhileFull(); !s.ok()) return s;
  if (queue_.size() >= options_.max_queue) {
    return {grpc::StatusCode::RESOURCE_EXHAUSTED,
            "the queue is full (" + std::to_string(options_.max_queue) + " jobs)"};
  }
  v1::Job j;
  j.set_job_id(NewId("j"));
  j.set_client_request_id(request.client_request_id());
  *j.mutable_spec() = request.spec();
  *j.mutable_labels() = request.labels();
  storage::JobStore jobs(db_);
  // The job and its first event commit together: a full disk refuses the job whole.
  const wheelwear::Status s = db_->Transaction("creating job " + j.job_id(), [&] {
    wheelwear::Status created = jobs.Create(j, NowMs(), job);
    if (!created.ok()) return created;
    last_seq_[j.job_id()] = 0;
    v1::JobEvent e;
    e.mutable_state()->set_state(v1::JOB_STATE_QUEUED);
    return Emit(j.job_id(), e);
  });
  Publish(s.ok());
  if (s.code() == wheelwear::Status::Code::kAlreadyExists) {
    // A retry of the same submission gets the job it made; another submission under the same
    // request id is refused rather than answered with a job that is not what it asked for.
    const std::map<std::string, std::string> asked(j.labels().begin(), j.labels().end());
    const std::map<std::string, std::string> made(job->labels().begin(), job->labels().end());
    if (google::protobuf::util::MessageDifferencer::Equals(job->spec(), j.spec()) &&
        asked == made) {
      return grpc::Status::OK;
    }
    const std::string made_id = job->job_id();
    job->Clear();
    return {grpc::StatusCode::ALREADY_EXISTS,
            "client_request_id: \"" + request.client_request_id() + "\" already made job " +
                made_id + " with another spec or labels; use a new id for a new job"};
  }
  if (!s.ok()) {
    last_seq_.erase(j.job_id());
    return ToGrpcStatus(s);
  }
  if (wheelwear::Status g = jobs.Get(j.job_id(), job); !g.ok()) return ToGrpcStatus(g);
  queue_.push_back(j.job_id());
  spdlog::info("job {} QUEUED", j.job_id());
  work_cv_.notify_one();
  return grpc::Status::OK;
}

grpc::Status JobManager::RefuseWhileFull() const {
  if (!storage_fault_) return grpc::Status::OK;
  return {grpc::StatusCode::RESOURCE_EXHAUSTED,
          "storage full, no new jobs until space is freed (delete ended jobs with `wheelwear "
          "delete`, or raise --max-database-bytes): " +
              *storage_fault_};
}

// Called with mu_ held.

grpc::Status JobManager::Cancel(const std::string& job_id, v1::Job* job) {
  std::string handle;
  bool elsewhere = false;
  {
    std::lock_guard lock(mu_);
    storage::JobStore jobs(db_);
    if (wheelwear::Status s = jobs.Get(job_id, job); !s.ok()) return ToGrpcStatus(s);
    if (IsTerminal(job->state())) return grpc::Status::OK;
    cancel_requested_.insert(job_id);
    ++interrupts_;
    elsewhere = executor_->RunsElsewhere(*this, job_id, &handle);
    if (job->state() == v1::JOB_STATE_QUEUED || elsewhere) {
      // Not started, or run elsewhere, which is told below: ended here and now. A local running
      // job stops at its next progress report (every 0.5 s of simulated time).
      queue_.erase(std::remove(queue_.begin(), queue_.end(), job_id), queue_.end());
      ChangeState(job_id, v1::JOB_STATE_CANCELLED, "cancelled");
    }
    if (wheelwear::Status s = jobs.Get(job_id, job); !s.ok()) return ToGrpcStatus(s);
  }
  if (elsewhere) executor_->CancelElsewhere(job_id, handle);
  return grpc::Status::OK;
}

grpc::Status JobManager::Delete(const std::string& job_id) {
  std::lock_guard lock(mu_);
  v1::Job job;
  if (wheelwear::Status s = storage::JobStore(db_).Get(job_id, &job); !s.ok()) {
    return ToGrpcStatus(s);
  }
  if (!IsTerminal(job.state())) {
    return {grpc::StatusCode::FAILED_PRECONDITION, "job " + job_id + " is " +
                                                       v1::JobStateName(job.state()) +
                                                       "; cancel it before deleting it"};
  }
  last_seq_.erase(job_id);
  hub_.Forget(job_id);
  return ToGrpcStatus(storage::JobStore(db_).Delete(job_id));
}

grpc::Status JobManager::SubmitSweep(const v1::SubmitSweepRequest& request, v1::Sweep* sweep) {
  const size_t limit = request.max_jobs() > 0
                           ? std::min<size_t>(request.max_jobs(), options_.max_sweep_jobs)
                           : options_.max_sweep_jobs;
  // Each job carries the sweep's labels, its id and one label per parameter.
  if (grpc::Status s = CheckLabels(request.labels(), 1 + request.parameters_size()); !s.ok()) {
    return s;
  }
  const std::string sweep_id = NewId("s");
  const auto lookup = Profiles();
  std::vector<v1::Job> jobs;
  const auto check = [&](const v1::JobSpec& spec, const std::string& field) -> grpc::Status {
    if (grpc::Status s = CheckLimits(spec, field); !s.ok()) return s;
    simulation::Case c;
    if (auto error = api::ToCase(spec, lookup, &c)) {
      return {grpc::StatusCode::INVALID_ARGUMENT, field + *error};
    }
    return grpc::Status::OK;
  };
  if (grpc::Status s = ExpandSweep(request, limit, sweep_id, check, &jobs); !s.ok()) return s;

  std::lock_guard lock(mu_);
  if (stopping_) return {grpc::StatusCode::UNAVAILABLE, "the daemon is shutting down"};
  if (grpc::Status s = RefuseWhileFull(); !s.ok()) return s;
  if (queue_.size() + jobs.size() > options_.max_queue) {
    return {grpc::StatusCode::RESOURCE_EXHAUSTED,
            "the queue cannot take " + std::to_string(jobs.size()) + " more jobs (" +
                std::to_string(queue_.size()) + " of " + std::to_string(options_.max_queue) +
                " queued)"};
  }
  std::string existing;
  const wheelwear::Status created = db_->Transaction("creating sweep " + sweep_id, [&] {
    wheelwear::Status st =
        storage::SweepStore(db_).Create(sweep_id, request, jobs, NowMs(), &existing);
    if (!st.ok()) return st;
    for (const auto& j : jobs) {
      last_seq_[j.job_id()] = 0;
      v1::JobEvent e;
      e.mutable_state()->set_state(v1::JOB_STATE_QUEUED);
      if (st = Emit(j.job_id(), e); !st.ok()) return st;
    }
    return st;
  });
  Publish(created.ok());
  if (created.code() == wheelwear::Status::Code::kAlreadyExists) {
    for (const auto& j : jobs) last_seq_.erase(j.job_id());
    return GetSweepLocked(existing, sweep);  // idempotent
  }
  if (!created.ok()) {
    for (const auto& j : jobs) last_seq_.erase(j.job_id());
    return ToGrpcStatus(created);
  }
  for (const auto& j : jobs) queue_.push_back(j.job_id());
  spdlog::info("sweep {} QUEUED with {} jobs", sweep_id, jobs.size());
  work_cv_.notify_all();
  return GetSweepLocked(sweep_id, sweep);
}

grpc::Status JobManager::GetSweep(const std::string& sweep_id, v1::Sweep* sweep) {
  std::lock_guard lock(mu_);
  return GetSweepLocked(sweep_id, sweep);
}

grpc::Status JobManager::GetSweepLocked(const std::string& sweep_id, v1::Sweep* sweep) {
  v1::SubmitSweepRequest request;
  std::int64_t created_ms = 0;
  std::vector<std::string> ids;
  if (wheelwear::Status s = storage::SweepStore(db_).Get(sweep_id, &request, &created_ms, &ids);
      !s.ok()) {
    return ToGrpcStatus(s);
  }
  sweep->set_sweep_id(sweep_id);
  *sweep->mutable_created_at() =
      google::protobuf::util::TimeUtil::MillisecondsToTimestamp(created_ms);
  for (const auto& p : request.parameters()) sweep->add_parameter_paths(p.path());
  double progress = 0;
  for (const auto& id : ids) {
    v1::Job job;
    if (!storage::JobStore(db_).Get(id, &job).ok()) continue;  // deleted since
    sweep->add_job_ids(id);
    v1::SweepJob* sj = sweep->add_jobs();
    sj->set_job_id(id);
    sj->set_state(job.state());
    sj->set_progress(job.progress());
    sj->set_error(job.error());
    for (const auto& p : request.parameters()) {
      const auto it = job.labels().find(p.path());
      if (it != job.labels().end()) (*sj->mutable_values())[p.path()] = it->second;
    }
    v1::Result result;
    if (storage::ResultStore(db_).Get(id, &result).ok()) *sj->mutable_wheels() = result.wheels();
    ++(*sweep->mutable_state_counts())[v1::JobStateName(job.state())];
    progress += job.progress();
  }
  sweep->set_progress(sweep->jobs_size() > 0 ? progress / sweep->jobs_size() : 0);
  return grpc::Status::OK;
}

grpc::Status JobManager::StartWork(const std::string& token, const v1::StartWorkRequest& request,
                                   v1::StartWorkResponse* response) {
  return executor_->StartWork(token, request, response);
}

grpc::Status JobManager::ReportWork(const std::string& token, const v1::ReportWorkRequest& request,
                                    v1::ReportWorkResponse* response) {
  return executor_->ReportWork(token, request, response);
}

grpc::Status JobManager::Status(v1::ServerStatus* status) {
  std::lock_guard lock(mu_);
  status->set_executor(ExecutorKindName(executor_->kind()));
  status->set_workers(executor_->workers());
  status->set_queue_length(static_cast<std::uint32_t>(queue_.size()));
  std::map<std::string, std::uint32_t> counts;
  if (wheelwear::Status s = storage::JobStore(db_).CountByState(&counts); !s.ok()) {
    return ToGrpcStatus(s);
  }
  for (const auto& [state, n] : counts) (*status->mutable_jobs_by_state())[state] = n;
  status->set_running(counts.count("RUNNING") != 0 ? counts["RUNNING"] : 0u);
  const auto now = std::chrono::steady_clock::now();
  constexpr auto kWindow = std::chrono::minutes(10);
  while (!ended_.empty() && now - ended_.front().first > kWindow) ended_.pop_front();
  const double window_s =
      std::chrono::duration<double>(
          std::min<std::chrono::steady_clock::duration>(now - started_, kWindow))
          .count();
  double simulated = 0;
  for (const auto& e : ended_) simulated += e.second;
  status->set_jobs_ended_recently(static_cast<std::uint32_t>(ended_.size()));
  status->set_jobs_per_minute(window_s > 0 ? 60.0 * static_cast<double>(ended_.size()) / window_s
                                           : 0);
  status->set_simulated_s_per_wall_s(window_s > 0 ? simulated / window_s : 0);
  status->set_uptime_s(std::chrono::duration<double>(now - started_).count());
  auto* l = status->mutable_limits();
  l->set_max_queue(static_cast<std::uint32_t>(options_.max_queue));
  l->set_max_sweep_jobs(static_cast<std::uint32_t>(options_.max_sweep_jobs));
  l->set_max_profile_points(static_cast<std::uint32_t>(options_.max_profile_points));
  l->set_max_simulated_time_s(options_.max_simulated_time_s);
  l->set_max_message_bytes(static_cast<std::uint32_t>(options_.max_message_bytes));
  l->set_max_job_bytes(options_.max_job_bytes);
  l->set_max_database_bytes(options_.max_database_bytes);
  std::uint64_t used = 0;
  if (db_->UsedBytes(&used).ok()) status->set_database_bytes(used);
  const storage::EventWriterStats w = writer_->stats();
  auto* ws = status->mutable_writer();
  ws->set_queued(w.queued);
  ws->set_max_queued(w.max_queued);
  ws->set_committed(w.committed);
  ws->set_batches(w.batches);
  ws->set_coalesced(w.coalesced);
  ws->set_producers_wait_s(w.waited_s);
  ws->set_dropped(w.dropped);
  if (storage_fault_) {
    status->set_storage_fault(*storage_fault_);
    status->set_storage_fault_s(std::chrono::duration<double>(now - storage_fault_since_).count());
  }
  return grpc::Status::OK;
}

}  // namespace wheelwear::server
