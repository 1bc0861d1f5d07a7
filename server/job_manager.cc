#include "server/job_manager.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/message_differencer.h>
#include <google/protobuf/util/time_util.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "jobspec/jobspec.h"
#include "server/auth.h"
#include "server/job_runner.h"
#include "sim/profile/builtin.h"
#include "storage/stores.h"

namespace wheelwear::server {
namespace {

std::int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

grpc::Status ToGrpc(const storage::Status& s) {
  using C = storage::Status::Code;
  switch (s.code()) {
    case C::kOk:
      return grpc::Status::OK;
    case C::kNotFound:
      return {grpc::StatusCode::NOT_FOUND, s.message()};
    case C::kAlreadyExists:
      return {grpc::StatusCode::ALREADY_EXISTS, s.message()};
    case C::kInvalidArgument:
      return {grpc::StatusCode::INVALID_ARGUMENT, s.message()};
    case C::kBusy:
      return {grpc::StatusCode::UNAVAILABLE, s.message()};
    case C::kFull:
      // Transient for the caller: it holds on and tries again once space is freed.
      return {grpc::StatusCode::UNAVAILABLE, "storage full (try again later): " + s.message()};
    default:
      return {grpc::StatusCode::INTERNAL, s.message()};
  }
}

std::string NewId(const char* prefix) {
  static std::mutex mu;
  static std::mt19937_64 rng{std::random_device{}()};
  std::lock_guard lock(mu);
  char id[24];
  std::snprintf(id, sizeof id, "%s-%012llx", prefix,
                static_cast<unsigned long long>(rng() & 0xffffffffffffULL));
  return id;
}

// A whole number as a JSON integer (so that integer fields such as track.seed take it, and its
// label reads "2", not "2.0"); any other as it is.
nlohmann::json Number(double x) {
  if (std::floor(x) == x && std::abs(x) < 9.0e15) return static_cast<std::int64_t>(x);
  return x;
}

// A count for a message: whole up to 1e15, else in three significant digits (never the
// int64 overflow of a cast).
std::string CountText(double n) {
  if (n < 1e15) return std::to_string(static_cast<long long>(n));
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", n);
  return text;
}

// The values one sweep parameter takes, as JSON; empty on success, else the reason.
std::optional<std::string> ParameterValues(const v1::SweepParameter& p, size_t limit,
                                           std::vector<nlohmann::json>* out) {
  if (p.values().values_size() > 0) {
    for (const auto& v : p.values().values()) {
      std::string text;
      if (!google::protobuf::util::MessageToJsonString(v, &text).ok()) return "values: unreadable";
      nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
      if (j.is_number()) j = Number(j.get<double>());
      if (!j.is_number() && !j.is_string() && !j.is_boolean()) {
        return "values: must be numbers, strings or booleans (got " + text + ")";
      }
      out->push_back(std::move(j));
    }
    return std::nullopt;
  }
  const auto& r = p.range();
  if (!(r.step() > 0)) {
    return "range.step: must be > 0 (got " + std::to_string(r.step()) + "); give values or a range";
  }
  if (!(r.stop() >= r.start())) return "range.stop: must not be below range.start";
  const double n = std::floor((r.stop() - r.start()) / r.step() + 1e-9) + 1;
  if (n > static_cast<double>(limit)) {
    return "range: " + CountText(n) + " values, more than the limit of " + std::to_string(limit);
  }
  for (int i = 0; i < static_cast<int>(n); ++i) {
    // To 12 significant digits: 0.1 + 2 x 0.1 is 0.3 here, not 0.30000000000000004.
    char text[32];
    std::snprintf(text, sizeof text, "%.12g", r.start() + i * r.step());
    out->push_back(Number(std::strtod(text, nullptr)));
  }
  return std::nullopt;
}

// Sets the dotted `path` of a JSON object, making objects on the way.
void SetPath(nlohmann::json* root, const std::string& path, const nlohmann::json& value) {
  nlohmann::json* node = root;
  size_t start = 0;
  while (true) {
    const size_t dot = path.find('.', start);
    const std::string key = path.substr(start, dot - start);
    if (dot == std::string::npos) {
      (*node)[key] = value;
      return;
    }
    if (!(*node)[key].is_object()) (*node)[key] = nlohmann::json::object();
    node = &(*node)[key];
    start = dot + 1;
  }
}

std::string LabelText(const nlohmann::json& v) {
  return v.is_string() ? v.get<std::string>() : v.dump();
}

std::string NewJobId() { return NewId("j"); }

// Labels are for finding jobs, not for carrying data: bounded so that one job cannot make every
// listing too large to send.
constexpr int kMaxLabels = 64;
constexpr size_t kMaxLabelKeyBytes = 128;
constexpr size_t kMaxLabelValueBytes = 1024;

bool HasControlCharacter(const std::string& text) {
  return std::any_of(text.begin(), text.end(),
                     [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; });
}

grpc::Status CheckLabels(const google::protobuf::Map<std::string, std::string>& labels, int added) {
  if (labels.size() + static_cast<size_t>(added) > static_cast<size_t>(kMaxLabels)) {
    return {grpc::StatusCode::INVALID_ARGUMENT,
            "labels: " + std::to_string(labels.size() + static_cast<size_t>(added)) +
                " labels, more than " + std::to_string(kMaxLabels)};
  }
  for (const auto& [key, value] : labels) {
    if (key.empty() || key.size() > kMaxLabelKeyBytes || HasControlCharacter(key)) {
      return {grpc::StatusCode::INVALID_ARGUMENT,
              "labels: a key must be 1 to " + std::to_string(kMaxLabelKeyBytes) +
                  " bytes without control characters (got one of " + std::to_string(key.size()) +
                  " bytes)"};
    }
    if (value.size() > kMaxLabelValueBytes || HasControlCharacter(value)) {
      return {grpc::StatusCode::INVALID_ARGUMENT, "labels[" + key + "]: a value must be at most " +
                                                      std::to_string(kMaxLabelValueBytes) +
                                                      " bytes without control characters (got " +
                                                      std::to_string(value.size()) + " bytes)"};
    }
  }
  return grpc::Status::OK;
}

constexpr size_t kMaxProfileNameBytes = 128;

// A job as listings show it: its spec's inline profiles without their points (GetJob has
// them), as ListProfiles shows profiles.
void WithoutInlinePoints(v1::Job* job) {
  for (v1::ProfileRef* ref : {job->mutable_spec()->mutable_wheel_profile(),
                              job->mutable_spec()->mutable_rail_profile()}) {
    if (ref->has_inline_()) {
      ref->mutable_inline_()->clear_y_m();
      ref->mutable_inline_()->clear_z_m();
    }
  }
}

}  // namespace

JobManager::JobManager(storage::Database* db, const JobManagerOptions& options,
                       storage::Database* reader)
    : db_(db), reader_(reader), options_(options) {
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
      if (handed && UsesSlurm()) {
        handed_.insert(j.job_id());
      } else if (state == v1::JOB_STATE_QUEUED) {
        queue_.push_back(j.job_id());
      } else if (!handed && !UsesSlurm()) {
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
  std::lock_guard lock(mu_);
  if (!workers_.empty() || stopping_) return;
  on_storage_health_ = std::move(on_storage_health);
  if (UsesSlurm()) {
    SlurmOptions o = options_.slurm;
    if (o.server_address.empty()) o.server_address = daemon_address;
    o.worker_checkpoint_interval_s =
        std::chrono::duration<double>(options_.checkpoint_interval).count();
    slurm_ = std::make_unique<Slurm>(o);
    spdlog::info("executor slurm: workers run {} and report to {}", o.worker_binary.string(),
                 o.server_address);
    workers_.emplace_back([this] { Dispatch(); });
  } else {
    for (int i = 0; i < std::max(1, options_.workers); ++i) {
      workers_.emplace_back([this] { Work(); });
    }
  }
}

JobManager::~JobManager() { Shutdown(); }

JobManager::Reading::Reading(JobManager* m)
    : lock_(m->reader_ != nullptr ? m->read_mu_ : m->mu_),
      db_(m->reader_ != nullptr ? m->reader_ : m->db_) {}

// Profiles by name: built-in ones first, then those uploaded to the database. Takes mu_ for the
// database read only, so validating a spec (which smooths profiles) holds nobody up; callers must
// not hold mu_.
jobspec::ProfileLookup JobManager::Profiles() {
  return [this](const std::string& name,
                profile::ProfileKind kind) -> std::optional<profile::Profile> {
    if (auto p = profile::BuiltinProfile(name)) return p;
    v1::Profile stored;
    {
      const Reading reading(this);
      if (!storage::ProfileStore(reading.db()).Get(name, &stored).ok()) return std::nullopt;
    }
    return jobspec::ProfileFromProto(stored, kind);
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
  for (auto& t : workers_) t.join();
  workers_.clear();
  // The events interrupted runs made are written, so that their replays skip them.
  writer_->Stop();
}

bool JobManager::Terminal(v1::JobState s) const {
  return s == v1::JOB_STATE_SUCCEEDED || s == v1::JOB_STATE_FAILED ||
         s == v1::JOB_STATE_CANCELLED || s == v1::JOB_STATE_STOPPED;
}

grpc::Status JobManager::CheckLimits(const v1::JobSpec& spec, const std::string& field) const {
  if (spec.simulated_time_s() > options_.max_simulated_time_s) {
    return {grpc::StatusCode::INVALID_ARGUMENT,
            field + "simulated_time_s: more than this daemon's limit of " +
                std::to_string(options_.max_simulated_time_s) + " s (--max-simulated-time-s; got " +
                std::to_string(spec.simulated_time_s()) + ")"};
  }
  for (const auto& [name, ref] : {std::pair{"wheel_profile", &spec.wheel_profile()},
                                  std::pair{"rail_profile", &spec.rail_profile()}}) {
    if (ref->ref_case() == v1::ProfileRef::kInline &&
        static_cast<size_t>(ref->inline_().y_m_size()) > options_.max_profile_points) {
      return {grpc::StatusCode::INVALID_ARGUMENT,
              field + name + ".inline.y_m: " + std::to_string(ref->inline_().y_m_size()) +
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
  if (auto error = jobspec::ToCase(request.spec(), Profiles(), &c)) {
    return {grpc::StatusCode::INVALID_ARGUMENT, "spec." + *error};
  }
  std::lock_guard lock(mu_);
  if (stopping_) return {grpc::StatusCode::UNAVAILABLE, "the daemon is shutting down"};
  if (queue_.size() >= options_.max_queue) {
    return {grpc::StatusCode::RESOURCE_EXHAUSTED,
            "the queue is full (" + std::to_string(options_.max_queue) + " jobs)"};
  }
  v1::Job j;
  j.set_job_id(NewJobId());
  j.set_client_request_id(request.client_request_id());
  *j.mutable_spec() = request.spec();
  *j.mutable_labels() = request.labels();
  storage::JobStore jobs(db_);
  // The job and its first event commit together: a full disk refuses the job whole.
  const storage::Status s = db_->Transaction("creating job " + j.job_id(), [&] {
    storage::Status created = jobs.Create(j, NowMs(), job);
    if (!created.ok()) return created;
    last_seq_[j.job_id()] = 0;
    v1::JobEvent e;
    e.mutable_state()->set_state(v1::JOB_STATE_QUEUED);
    return Emit(j.job_id(), e);
  });
  Publish(s.ok());
  if (s.code() == storage::Status::Code::kAlreadyExists) {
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
    return ToGrpc(s);
  }
  if (storage::Status g = jobs.Get(j.job_id(), job); !g.ok()) return ToGrpc(g);
  queue_.push_back(j.job_id());
  spdlog::info("job {} QUEUED", j.job_id());
  work_cv_.notify_one();
  return grpc::Status::OK;
}

// Called with mu_ held.
storage::Status JobManager::Emit(const std::string& job_id, v1::JobEvent event) {
  event.set_seq(++last_seq_[job_id]);
  *event.mutable_time() = google::protobuf::util::TimeUtil::MillisecondsToTimestamp(NowMs());
  if (storage::Status s = storage::EventLog(db_).Append(job_id, {event}); !s.ok()) {
    storage::EventLog(db_).LastSeq(job_id, &last_seq_[job_id]);  // no gap for the next one
    return storage::Status::Error(s.code(), "job " + job_id + ": " + s.message());
  }
  if (db_->in_transaction()) {
    hub_.Stage(job_id, std::move(event));  // published at the commit
  } else {
    hub_.Add(job_id, std::move(event));
  }
  return storage::Status::Ok();
}

void JobManager::Publish(bool committed) {
  for (const auto& [id, e] : hub_.Publish(committed)) {
    if (!committed) {
      storage::EventLog(db_).LastSeq(id, &last_seq_[id]);
      continue;
    }
    if (!e->has_state()) continue;
    // Stored: logged once, and an end counted in the throughput.
    const v1::JobState state = e->state().state();
    spdlog::info("job {} {}{}", id, storage::JobStateName(state),
                 e->state().reason().empty() ? "" : ": " + e->state().reason());
    v1::Job job;
    if (Terminal(state) && storage::JobStore(db_).Get(id, &job).ok()) {
      ended_.emplace_back(std::chrono::steady_clock::now(),
                          job.progress() * job.spec().simulated_time_s());
    }
  }
}

bool JobManager::StoredCheckpoint(const std::string& job_id, v1::EngineCheckpoint* cp) {
  std::uint64_t seq = 0;
  double t = 0;
  std::string state;
  return storage::CheckpointStore(db_).Get(job_id, &seq, &t, &state).ok() &&
         cp->ParseFromString(state);
}

std::uint64_t JobManager::StoredRunEvents(const std::string& id) {
  std::uint64_t last = 0;
  std::uint64_t unnumbered = 0;  // stored by a build before run_index: their count is their place
  std::uint64_t after = 0;
  while (true) {
    std::vector<v1::JobEvent> page;
    if (!storage::EventLog(db_).ReadAfter(id, after, 1000, &page).ok() || page.empty()) break;
    for (const auto& e : page) {
      if (!e.has_progress() && !e.has_snapshot() && !e.has_history()) continue;
      last = std::max(last, e.run_index());
      unnumbered += e.run_index() == 0 ? 1u : 0u;
    }
    after = page.back().seq();
  }
  return std::max(last, unnumbered);
}

void JobManager::Write(std::vector<storage::EventWriter::Item>* batch) {
  // A database locked by another connection (or a disk that does not answer within the busy
  // timeout) holds the batch here, not lost: the runs go on until the writer's queue is full,
  // then wait behind it. A full disk (or the --max-database-bytes quota) holds it the same way,
  // reported in status and health, until space is freed or storage_full_timeout has passed;
  // then the batch's jobs fail with the reason (their unstored events are dropped, never
  // acknowledged to anyone).
  for (int attempt = 1;; ++attempt) {
    std::unique_lock lock(mu_);
    // Of a job failed for want of space only its end is stored, and as that failure.
    std::erase_if(*batch, [&](storage::EventWriter::Item& item) {
      const auto failed = storage_failed_.find(item.job_id);
      if (failed == storage_failed_.end()) return false;
      if (!item.event.has_state() || !Terminal(item.event.state().state())) return true;
      item.event.mutable_state()->set_state(v1::JOB_STATE_FAILED);
      item.event.mutable_state()->set_reason(failed->second);
      return false;
    });
    const storage::Status s = db_->Transaction(
        "writing " + std::to_string(batch->size()) + " events of running jobs", [&] {
          for (const auto& item : *batch) {
            if (!item.checkpoint) {
              if (storage::Status e = IngestLocked(item.job_id, item.event); !e.ok()) return e;
              continue;
            }
            // Behind every event before it: a resumed run makes none of those again.
            if (storage::Status c = storage::CheckpointStore(db_).Put(
                    item.job_id, last_seq_[item.job_id], item.checkpoint->simulated_time_s(),
                    item.checkpoint->SerializeAsString());
                !c.ok()) {
              return c;
            }
          }
          return storage::Status::Ok();
        });
    Publish(s.ok());
    if (s.ok()) {
      for (const auto& item : *batch) {
        if (item.event.has_state() && Terminal(item.event.state().state())) {
          storage_failed_.erase(item.job_id);
        }
      }
      if (storage_fault_) ClearStorageFault();
      return;
    }
    const bool full = s.code() == storage::Status::Code::kFull;
    if ((!full && s.code() != storage::Status::Code::kBusy) || (stopping_ && attempt >= 3)) {
      // Lost events of a job that has not ended are made again by its replay at the next start.
      spdlog::error("{}", s.message());
      batch->clear();  // none stored
      return;
    }
    if (full) {
      NoteStorageFull(s.message());
      if (std::chrono::steady_clock::now() - storage_fault_since_ > options_.storage_full_timeout) {
        FailForStorage(*batch);
      }
    } else {
      spdlog::warn("{} (attempt {}); trying again", s.message(), attempt);
    }
    lock.unlock();
    std::this_thread::sleep_for(std::chrono::milliseconds(full ? 500 : 100));
  }
}

void JobManager::NoteStorageFull(const std::string& message) {
  const auto now = std::chrono::steady_clock::now();
  if (!storage_fault_) {
    storage_fault_since_ = now;
    storage_fault_logged_ = now;
    spdlog::error(
        "storage full: {}; holding the events of running jobs until space is freed "
        "(their runs wait), failing them after {} s",
        message, std::chrono::duration<double>(options_.storage_full_timeout).count());
    if (on_storage_health_) on_storage_health_(false);
  } else if (now - storage_fault_logged_ > std::chrono::seconds(30)) {
    storage_fault_logged_ = now;
    spdlog::warn("storage still full after {:.0f} s: {}",
                 std::chrono::duration<double>(now - storage_fault_since_).count(), message);
  }
  storage_fault_ = message;
}

void JobManager::ClearStorageFault() {
  spdlog::info(
      "storage writable again after {:.1f} s",
      std::chrono::duration<double>(std::chrono::steady_clock::now() - storage_fault_since_)
          .count());
  storage_fault_.reset();
  if (on_storage_health_) on_storage_health_(true);
}

void JobManager::FailForStorage(const std::vector<storage::EventWriter::Item>& batch) {
  const std::string reason =
      "storage full for more than " +
      std::to_string(
          std::chrono::duration_cast<std::chrono::seconds>(options_.storage_full_timeout).count()) +
      " s (--storage-full-timeout-s): " + storage_fault_.value_or("");
  bool any = false;
  for (const auto& item : batch) {
    if (storage_failed_.emplace(item.job_id, reason).second) {
      spdlog::error("job {}: failing it: {}", item.job_id, reason);
      any = true;
    }
  }
  if (any) interrupts_.fetch_add(1);  // its run stops at its next report
}

storage::Status JobManager::Ingest(const std::string& id, const v1::JobEvent& e) {
  // The event and what it carries commit together: a crash leaves both or neither.
  const storage::Status s =
      db_->Transaction("taking in an event of " + id, [&] { return IngestLocked(id, e); });
  Publish(s.ok());
  if (!s.ok()) spdlog::error("{}", s.message());
  return s;
}

storage::Status JobManager::IngestLocked(const std::string& id, const v1::JobEvent& e) {
  // Every store's answer is checked: an event is never committed without what it carries (a
  // full disk fails one statement and leaves the transaction open).
  storage::Status s;
  switch (e.event_case()) {
    case v1::JobEvent::kProgress:
      s = storage::JobStore(db_).SetProgress(id, e.progress().fraction());
      break;
    case v1::JobEvent::kSnapshot:
      s = storage::SnapshotStore(db_).Put(id, e.snapshot());
      break;
    case v1::JobEvent::kResult:
      s = storage::ResultStore(db_).Put(id, e.result());
      break;
    case v1::JobEvent::kState: {
      const v1::JobState state = e.state().state();
      if (state == v1::JOB_STATE_SUCCEEDED || state == v1::JOB_STATE_STOPPED) {
        s = storage::JobStore(db_).SetProgress(id, 1.0);
      }
      if (s.ok()) s = storage::JobStore(db_).SetState(id, state, e.state().reason(), NowMs());
      if (s.ok() && Terminal(state)) {
        cancel_requested_.erase(id);
        handed_.erase(id);
        ended_in_slurm_.erase(id);
        storage::CheckpointStore(db_).Delete(id);  // ended: nothing to resume
      }
      break;
    }
    default:
      break;
  }
  if (!s.ok()) return s;
  return Emit(id, e);
}

void JobManager::ChangeState(const std::string& id, v1::JobState state, const std::string& reason) {
  v1::JobEvent e;
  e.mutable_state()->set_state(state);
  e.mutable_state()->set_reason(reason);
  Ingest(id, e);
}

void JobManager::Work() {
  while (true) {
    std::string id;
    {
      std::unique_lock lock(mu_);
      work_cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      id = queue_.front();
      queue_.pop_front();
    }
    RunLocal(id);
  }
}

void JobManager::RunLocal(const std::string& id) {
  v1::Job job;
  simulation::Case c;
  std::uint64_t stored = 0;  // run_index of the last event a replay reproduces and does not store
  std::optional<simulation::Checkpoint> resume;  // a replay's checkpoint, when it has one
  std::uint64_t resume_run_index = 0;
  bool replay = false;
  // Runnable: queued, or interrupted and to be replayed.
  auto runnable = [&] {
    return job.state() == v1::JOB_STATE_QUEUED || (replay && job.state() == v1::JOB_STATE_RUNNING);
  };
  {
    std::lock_guard lock(mu_);
    if (auto it = replay_.find(id); it != replay_.end()) {
      replay = true;
      stored = it->second;
      replay_.erase(it);
    }
    if (!storage::JobStore(db_).Get(id, &job).ok() || !runnable()) return;
  }
  const std::optional<std::string> invalid = jobspec::ToCase(job.spec(), Profiles(), &c);
  // The count of cancellations and shutdowns when the run starts, read under the lock that
  // orders them: one that comes later changes it, and the run sees that at its next report.
  std::uint64_t interrupts = 0;
  {
    std::lock_guard lock(mu_);
    // Cancelled (or deleted) while its spec was being read: a queued job's cancellation is final.
    if (!storage::JobStore(db_).Get(id, &job).ok() || !runnable()) return;
    if (cancel_requested_.count(id) != 0) return;
    // The daemon is stopping: the job stays as it is (queued, or running to be resumed).
    if (stopping_) return;
    interrupts = interrupts_.load();
    if (invalid) return ChangeState(id, v1::JOB_STATE_FAILED, *invalid);
    std::string how;
    if (replay) {
      v1::EngineCheckpoint cp;
      simulation::Checkpoint parsed;
      if (StoredCheckpoint(id, &cp) && CheckpointFromProto(cp, c, &parsed)) {
        resume = std::move(parsed);
        resume_run_index = cp.run_index();
        char text[160];
        std::snprintf(text, sizeof text,
                      "resumed after the daemon stopped: going on from its checkpoint at t = "
                      "%.3f s",
                      cp.simulated_time_s());
        how = text;
      } else {
        how =
            "resumed after the daemon stopped: replaying the run from its start, skipping its "
            "first " +
            std::to_string(stored) + " progress, snapshot and history events";
      }
    }
    ChangeState(id, v1::JOB_STATE_RUNNING, how);
  }
  // Stopped by the daemon's shutdown: the run's events go on being stored up to its next
  // progress report, where it stops with a checkpoint.
  bool shutting_down = false;
  JobCheckpoints checkpoints;
  if (resume) {
    checkpoints.resume = &*resume;
    checkpoints.resume_run_index = resume_run_index;
  }
  checkpoints.due = CheckpointEvery(options_.checkpoint_interval, &shutting_down);
  checkpoints.save = [&](v1::EngineCheckpoint cp) {
    writer_->Append(id, std::make_shared<const v1::EngineCheckpoint>(std::move(cp)));
  };
  auto sink = [&](v1::JobEvent e) {
    if (interrupts_.load() != interrupts) {
      std::lock_guard lock(mu_);
      interrupts = interrupts_.load();
      if (cancel_requested_.count(id) != 0 || storage_failed_.count(id) != 0) return false;
      shutting_down = stopping_;
    }
    if (e.run_index() > stored) writer_->Append(id, std::move(e));  // else stored before
    return !shutting_down;
  };
  const JobRunOutcome outcome = RunJob(c, sink, checkpoints);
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

grpc::Status JobManager::Get(const std::string& job_id, v1::Job* job) {
  const Reading reading(this);
  return ToGrpc(storage::JobStore(reading.db()).Get(job_id, job));
}

grpc::Status JobManager::List(const v1::ListJobsRequest& request, v1::ListJobsResponse* response) {
  storage::JobFilter f;
  f.state = request.state();
  for (const auto& [k, v] : request.labels()) f.labels[k] = v;
  if (!request.sweep_id().empty()) f.labels["sweep"] = request.sweep_id();
  f.created_after_ms =
      google::protobuf::util::TimeUtil::TimestampToMilliseconds(request.created_after());
  const int size = request.page_size() > 0 ? std::min(request.page_size(), 1000) : 100;
  f.limit = size + 1;
  f.after_job_id = request.page_token();
  std::vector<v1::Job> jobs;
  const Reading reading(this);
  if (!f.after_job_id.empty()) {
    v1::Job at;
    if (!storage::JobStore(reading.db()).Get(f.after_job_id, &at).ok()) {
      return {grpc::StatusCode::INVALID_ARGUMENT,
              "page_token: not one a listing gave (no job " + f.after_job_id.substr(0, 64) + ")"};
    }
  }
  if (storage::Status s = storage::JobStore(reading.db()).List(f, &jobs); !s.ok()) return ToGrpc(s);
  // A page ends at `size` jobs or at half a message, whichever comes first.
  const size_t max_bytes = options_.max_message_bytes / 2;
  size_t bytes = 0;
  for (size_t i = 0; i < jobs.size() && static_cast<int>(i) < size; ++i) {
    WithoutInlinePoints(&jobs[i]);
    const size_t job_bytes = jobs[i].ByteSizeLong();
    if (i > 0 && bytes + job_bytes > max_bytes) {
      response->set_next_page_token(response->jobs(response->jobs_size() - 1).job_id());
      return grpc::Status::OK;
    }
    bytes += job_bytes;
    *response->add_jobs() = std::move(jobs[i]);
  }
  if (static_cast<int>(jobs.size()) > size) {
    response->set_next_page_token(response->jobs(size - 1).job_id());
  }
  return grpc::Status::OK;
}

grpc::Status JobManager::Cancel(const std::string& job_id, v1::Job* job) {
  std::string slurm_id;
  Slurm* slurm = nullptr;  // read under the lock: Start sets it
  {
    std::lock_guard lock(mu_);
    storage::JobStore jobs(db_);
    if (storage::Status s = jobs.Get(job_id, job); !s.ok()) return ToGrpc(s);
    if (Terminal(job->state())) return grpc::Status::OK;
    cancel_requested_.insert(job_id);
    ++interrupts_;
    storage::ExecutorJob record;
    const bool handed =
        handed_.count(job_id) != 0 && storage::ExecutorStore(db_).Get(job_id, &record).ok();
    if (job->state() == v1::JOB_STATE_QUEUED || handed) {
      // Not started, or run by Slurm, which is told below: ended here and now. A local running
      // job stops at its next progress report (every 0.5 s of simulated time).
      queue_.erase(std::remove(queue_.begin(), queue_.end(), job_id), queue_.end());
      ChangeState(job_id, v1::JOB_STATE_CANCELLED, "cancelled");
      if (handed) slurm_id = record.external_id;
    }
    slurm = slurm_.get();
    if (storage::Status s = jobs.Get(job_id, job); !s.ok()) return ToGrpc(s);
  }
  // Before Start (a restart's first instants) there is no Slurm yet: the worker then learns of
  // the cancellation from its next report.
  if (!slurm_id.empty() && slurm != nullptr) {
    std::string error;
    if (!slurm->Cancel(slurm_id, &error)) spdlog::warn("job {}: {}", job_id, error);
  }
  return grpc::Status::OK;
}

grpc::Status JobManager::Result(const std::string& job_id, v1::Result* result) {
  const Reading reading(this);
  storage::Database* const db = reading.db();
  v1::Job job;
  if (storage::Status s = storage::JobStore(db).Get(job_id, &job); !s.ok()) return ToGrpc(s);
  const storage::Status s = storage::ResultStore(db).Get(job_id, result);
  if (s.code() == storage::Status::Code::kNotFound) {
    return {grpc::StatusCode::FAILED_PRECONDITION,
            "job " + job_id + " has no result (it is " + storage::JobStateName(job.state()) + ")"};
  }
  return ToGrpc(s);
}

grpc::Status JobManager::History(const v1::GetWearHistoryRequest& request,
                                 v1::WearHistory* history) {
  if (request.wheel() < v1::WHEEL_LF || request.wheel() > v1::WHEEL_RR) {
    return {grpc::StatusCode::INVALID_ARGUMENT,
            "wheel: must be LF, RF, LR or RR (got " + std::to_string(request.wheel()) + ")"};
  }
  const Reading reading(this);
  storage::Database* const db = reading.db();
  v1::Job job;
  if (storage::Status s = storage::JobStore(db).Get(request.job_id(), &job); !s.ok()) {
    return ToGrpc(s);
  }
  std::vector<v1::ProfileSnapshot> snapshots;
  if (storage::Status s = storage::SnapshotStore(db).History(request.job_id(), request.wheel(),
                                                             request.min_distance_m(),
                                                             request.max_distance_m(), &snapshots);
      !s.ok()) {
    return ToGrpc(s);
  }
  history->set_job_id(request.job_id());
  history->set_wheel(request.wheel());
  for (auto& s : snapshots) *history->add_snapshots() = std::move(s);
  return grpc::Status::OK;
}

grpc::Status JobManager::TimeHistory(const std::string& job_id,
                                     std::vector<v1::HistoryChunk>* chunks) {
  const Reading reading(this);
  storage::Database* const db = reading.db();
  v1::Job job;
  if (storage::Status s = storage::JobStore(db).Get(job_id, &job); !s.ok()) return ToGrpc(s);
  std::vector<v1::JobEvent> events;
  if (storage::Status s = storage::EventLog(db).ReadOfType(job_id, "history", &events); !s.ok()) {
    return ToGrpc(s);
  }
  if (events.empty()) {
    return {grpc::StatusCode::FAILED_PRECONDITION,
            "job " + job_id + " has no time history (it is " + storage::JobStateName(job.state()) +
                "; the history comes at the end of the run)"};
  }
  for (auto& e : events) chunks->push_back(std::move(*e.mutable_history()));
  return grpc::Status::OK;
}

grpc::Status JobManager::Events(const std::string& job_id, std::uint64_t after,
                                std::chrono::milliseconds wait, bool light,
                                std::vector<EventPtr>* events, bool* ended) {
  constexpr size_t kMaxEvents = 500;
  *ended = false;
  const auto deadline = std::chrono::steady_clock::now() + wait;
  while (true) {
    // Recent events from memory when they reach back far enough, else from storage (without
    // the manager's lock: the reader connection sees every committed event, and the hub
    // publishes only committed ones).
    if (!hub_.Recent(job_id, after, light, kMaxEvents, events)) {
      v1::Job job;
      std::vector<v1::JobEvent> stored;
      {
        const Reading reading(this);
        // The job first: when it had ended then, every event of it is stored by now.
        if (storage::Status s = storage::JobStore(reading.db()).Get(job_id, &job); !s.ok()) {
          return ToGrpc(s);
        }
        if (storage::Status s =
                storage::EventLog(reading.db()).ReadAfter(job_id, after, kMaxEvents, &stored);
            !s.ok()) {
          return ToGrpc(s);
        }
      }
      for (auto& e : stored) {
        auto whole = std::make_shared<const v1::JobEvent>(std::move(e));
        events->push_back(light ? EventHub::Light(whole) : whole);
      }
      if (events->empty() && Terminal(job.state())) *ended = true;
    }
    if (!events->empty() || *ended) return grpc::Status::OK;
    if (!hub_.WaitNewer(job_id, after, deadline)) return grpc::Status::OK;
  }
}

grpc::Status JobManager::Delete(const std::string& job_id) {
  std::lock_guard lock(mu_);
  v1::Job job;
  if (storage::Status s = storage::JobStore(db_).Get(job_id, &job); !s.ok()) return ToGrpc(s);
  if (!Terminal(job.state())) {
    return {grpc::StatusCode::FAILED_PRECONDITION, "job " + job_id + " is " +
                                                       storage::JobStateName(job.state()) +
                                                       "; cancel it before deleting it"};
  }
  last_seq_.erase(job_id);
  hub_.Forget(job_id);
  return ToGrpc(storage::JobStore(db_).Delete(job_id));
}

std::optional<std::string> JobManager::JobUsingProfile(const std::string& name) {
  for (v1::JobState state : {v1::JOB_STATE_QUEUED, v1::JOB_STATE_RUNNING}) {
    storage::JobFilter f;
    f.state = state;
    f.limit = 100000;
    std::vector<v1::Job> jobs;
    storage::JobStore(db_).List(f, &jobs);
    for (const auto& j : jobs) {
      for (const auto* ref : {&j.spec().wheel_profile(), &j.spec().rail_profile()}) {
        if (ref->ref_case() == v1::ProfileRef::kName && ref->name() == name) return j.job_id();
      }
    }
  }
  return std::nullopt;
}

grpc::Status JobManager::UploadProfile(const v1::UploadProfileRequest& request,
                                       v1::Profile* stored) {
  const v1::Profile& in = request.profile();
  if (in.name().empty()) return {grpc::StatusCode::INVALID_ARGUMENT, "profile.name: is empty"};
  if (in.name().size() > kMaxProfileNameBytes || HasControlCharacter(in.name())) {
    return {grpc::StatusCode::INVALID_ARGUMENT,
            "profile.name: must be at most " + std::to_string(kMaxProfileNameBytes) +
                " bytes without control characters such as a newline (got " +
                std::to_string(in.name().size()) + " bytes)"};
  }
  if (in.kind() != v1::PROFILE_KIND_WHEEL && in.kind() != v1::PROFILE_KIND_RAIL) {
    return {grpc::StatusCode::INVALID_ARGUMENT,
            "profile.kind: must be WHEEL or RAIL (got " + std::to_string(in.kind()) + ")"};
  }
  if (in.y_m_size() != in.z_m_size()) {
    return {grpc::StatusCode::INVALID_ARGUMENT, "profile.z_m: " + std::to_string(in.z_m_size()) +
                                                    " values for " + std::to_string(in.y_m_size()) +
                                                    " y_m values"};
  }
  if (static_cast<size_t>(in.y_m_size()) > options_.max_profile_points) {
    return {grpc::StatusCode::INVALID_ARGUMENT, "profile.y_m: " + std::to_string(in.y_m_size()) +
                                                    " points, more than this daemon's limit of " +
                                                    std::to_string(options_.max_profile_points) +
                                                    " (--max-profile-points)"};
  }
  if (profile::BuiltinProfile(in.name())) {
    return {grpc::StatusCode::ALREADY_EXISTS,
            "profile.name: \"" + in.name() + "\" is a built-in profile"};
  }
  const profile::Profile p = jobspec::ProfileFromProto(in, in.kind() == v1::PROFILE_KIND_RAIL
                                                               ? profile::ProfileKind::kRail
                                                               : profile::ProfileKind::kWheel);
  if (auto error = profile::ValidateProfile(p)) {
    return {grpc::StatusCode::INVALID_ARGUMENT, "profile: " + *error};
  }
  std::lock_guard lock(mu_);
  if (request.overwrite()) {
    if (auto job = JobUsingProfile(in.name())) {
      return {grpc::StatusCode::FAILED_PRECONDITION,
              "profile " + in.name() + " is used by job " + *job + ", which has not ended"};
    }
  }
  if (storage::Status s = storage::ProfileStore(db_).Put(in, request.overwrite(), NowMs());
      !s.ok()) {
    return ToGrpc(s);
  }
  return ToGrpc(storage::ProfileStore(db_).Get(in.name(), stored));
}

grpc::Status JobManager::GetProfile(const std::string& name, v1::Profile* out) {
  if (auto p = profile::BuiltinProfile(name)) {
    *out = jobspec::ProfileToProto(*p);
    return grpc::Status::OK;
  }
  const Reading reading(this);
  storage::Database* const db = reading.db();
  return ToGrpc(storage::ProfileStore(db).Get(name, out));
}

grpc::Status JobManager::ListProfiles(const v1::ListProfilesRequest& request,
                                      v1::ListProfilesResponse* response) {
  const int size = request.page_size() > 0 ? std::min(request.page_size(), 1000) : 100;
  std::vector<v1::Profile> found;
  const Reading reading(this);
  storage::Database* const db = reading.db();
  if (storage::Status s =
          storage::ProfileStore(db).List(request.kind(), size + 1, request.page_token(), &found);
      !s.ok()) {
    return ToGrpc(s);
  }
  for (int i = 0; i < static_cast<int>(found.size()) && i < size; ++i) {
    *response->add_profiles() = found[static_cast<size_t>(i)];
  }
  if (static_cast<int>(found.size()) > size) {
    response->set_next_page_token(found[static_cast<size_t>(size - 1)].name());
  }
  return grpc::Status::OK;
}

grpc::Status JobManager::DeleteProfile(const std::string& name) {
  if (profile::BuiltinProfile(name)) {
    return {grpc::StatusCode::FAILED_PRECONDITION, "profile " + name + " is built in"};
  }
  std::lock_guard lock(mu_);
  if (auto job = JobUsingProfile(name)) {
    return {grpc::StatusCode::FAILED_PRECONDITION,
            "profile " + name + " is used by job " + *job + ", which has not ended"};
  }
  return ToGrpc(storage::ProfileStore(db_).Delete(name));
}

grpc::Status JobManager::SubmitSweep(const v1::SubmitSweepRequest& request, v1::Sweep* sweep) {
  const size_t limit = request.max_jobs() > 0
                           ? std::min<size_t>(request.max_jobs(), options_.max_sweep_jobs)
                           : options_.max_sweep_jobs;
  // Each job carries the sweep's labels, its id and one label per parameter.
  if (grpc::Status s = CheckLabels(request.labels(), 1 + request.parameters_size()); !s.ok()) {
    return s;
  }
  // Every combination, the first parameter varying slowest.
  std::vector<std::vector<nlohmann::json>> values;
  std::set<std::string> paths;
  double combinations = 1;
  for (int i = 0; i < request.parameters_size(); ++i) {
    const auto& p = request.parameters(i);
    const std::string field = "parameters[" + std::to_string(i) + "]";
    if (p.path().empty()) return {grpc::StatusCode::INVALID_ARGUMENT, field + ".path: is empty"};
    if (p.path() == "sweep" || !paths.insert(p.path()).second) {
      return {grpc::StatusCode::INVALID_ARGUMENT,
              field + ".path: \"" + p.path() + "\" is given twice or is reserved"};
    }
    values.emplace_back();
    if (auto error = ParameterValues(p, limit, &values.back())) {
      return {grpc::StatusCode::INVALID_ARGUMENT, field + "." + *error};
    }
    combinations *= static_cast<double>(values.back().size());
  }
  if (combinations > static_cast<double>(limit)) {
    return {grpc::StatusCode::INVALID_ARGUMENT, "parameters: " + CountText(combinations) +
                                                    " combinations, more than the limit of " +
                                                    std::to_string(limit)};
  }
  std::string base_text;
  google::protobuf::util::JsonPrintOptions print;
  print.preserve_proto_field_names = true;
  if (!google::protobuf::util::MessageToJsonString(request.base(), &base_text, print).ok()) {
    return {grpc::StatusCode::INVALID_ARGUMENT, "base: cannot be written as JSON"};
  }
  const nlohmann::json base = nlohmann::json::parse(base_text);
  const std::string sweep_id = NewId("s");
  std::vector<v1::Job> jobs;
  const auto lookup = Profiles();
  std::vector<size_t> at(values.size(), 0);
  for (size_t n = 0; n < static_cast<size_t>(combinations); ++n) {
    nlohmann::json spec_json = base;
    v1::Job job;
    *job.mutable_labels() = request.labels();
    (*job.mutable_labels())["sweep"] = sweep_id;
    std::string what;
    for (size_t k = 0; k < values.size(); ++k) {
      const auto& v = values[k][at[k]];
      SetPath(&spec_json, request.parameters(static_cast<int>(k)).path(), v);
      (*job.mutable_labels())[request.parameters(static_cast<int>(k)).path()] = LabelText(v);
      what += (what.empty() ? "" : ", ") + request.parameters(static_cast<int>(k)).path() + "=" +
              LabelText(v);
    }
    const std::string field = "combination " + std::to_string(n) + " (" + what + "): ";
    if (auto error = jobspec::ParseCaseJson(spec_json.dump(), job.mutable_spec())) {
      return {grpc::StatusCode::INVALID_ARGUMENT, field + *error};
    }
    if (grpc::Status s = CheckLimits(job.spec(), field + "spec."); !s.ok()) return s;
    simulation::Case c;
    if (auto error = jobspec::ToCase(job.spec(), lookup, &c)) {
      return {grpc::StatusCode::INVALID_ARGUMENT, field + "spec." + *error};
    }
    job.set_job_id(NewJobId());
    jobs.push_back(std::move(job));
    for (size_t k = values.size(); k-- > 0;) {  // the odometer
      if (++at[k] < values[k].size()) break;
      at[k] = 0;
    }
  }

  std::lock_guard lock(mu_);
  if (stopping_) return {grpc::StatusCode::UNAVAILABLE, "the daemon is shutting down"};
  if (queue_.size() + jobs.size() > options_.max_queue) {
    return {grpc::StatusCode::RESOURCE_EXHAUSTED,
            "the queue cannot take " + std::to_string(jobs.size()) + " more jobs (" +
                std::to_string(queue_.size()) + " of " + std::to_string(options_.max_queue) +
                " queued)"};
  }
  std::string existing;
  const storage::Status created = db_->Transaction("creating sweep " + sweep_id, [&] {
    storage::Status st =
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
  if (created.code() == storage::Status::Code::kAlreadyExists) {
    for (const auto& j : jobs) last_seq_.erase(j.job_id());
    return GetSweepLocked(existing, sweep);  // idempotent
  }
  if (!created.ok()) {
    for (const auto& j : jobs) last_seq_.erase(j.job_id());
    return ToGrpc(created);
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
  if (storage::Status s = storage::SweepStore(db_).Get(sweep_id, &request, &created_ms, &ids);
      !s.ok()) {
    return ToGrpc(s);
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
    ++(*sweep->mutable_state_counts())[storage::JobStateName(job.state())];
    progress += job.progress();
  }
  sweep->set_progress(sweep->jobs_size() > 0 ? progress / sweep->jobs_size() : 0);
  return grpc::Status::OK;
}

grpc::Status JobManager::Authorize(const std::string& job_id, const std::string& token,
                                   storage::ExecutorJob* record) {
  // The same answer for an unknown job and a wrong token: a caller learns nothing of either.
  if (token.empty() || !storage::ExecutorStore(db_).Get(job_id, record).ok() ||
      !SameToken(token, record->token)) {
    return {grpc::StatusCode::UNAUTHENTICATED,
            "no valid worker token for job " + job_id + " (authorization: Bearer <token>)"};
  }
  return grpc::Status::OK;
}

grpc::Status JobManager::StartWork(const std::string& token, const v1::StartWorkRequest& request,
                                   v1::StartWorkResponse* response) {
  std::lock_guard lock(mu_);
  storage::ExecutorJob record;
  if (grpc::Status s = Authorize(request.job_id(), token, &record); !s.ok()) return s;
  const std::string& id = request.job_id();
  v1::Job job;
  if (storage::Status s = storage::JobStore(db_).Get(id, &job); !s.ok()) return ToGrpc(s);
  if (Terminal(job.state())) {
    response->set_run(false);
    response->set_reason(std::string("the job is ") + storage::JobStateName(job.state()));
    return grpc::Status::OK;
  }
  // A worker starting again (Slurm requeued its task, or another attempt) numbers its events
  // afresh; it goes on from the last checkpoint an earlier one reported, else from the start.
  storage::ExecutorStore(db_).SetReportedSeq(id, 0);
  if (job.state() == v1::JOB_STATE_QUEUED) ChangeState(id, v1::JOB_STATE_RUNNING, "");
  if (storage::Status s = storage::JobStore(db_).Get(id, &job); !s.ok()) return ToGrpc(s);
  // Stored profiles travel inline: the worker has no database.
  for (v1::ProfileRef* ref :
       {job.mutable_spec()->mutable_wheel_profile(), job.mutable_spec()->mutable_rail_profile()}) {
    if (ref->ref_case() != v1::ProfileRef::kName || profile::BuiltinProfile(ref->name())) continue;
    v1::Profile stored;
    if (storage::Status s = storage::ProfileStore(db_).Get(ref->name(), &stored); !s.ok()) {
      ChangeState(id, v1::JOB_STATE_FAILED, "spec: " + s.message());
      response->set_run(false);
      response->set_reason(s.message());
      return grpc::Status::OK;
    }
    *ref->mutable_inline_() = stored;
  }
  response->set_run(true);
  response->set_skip_events(StoredRunEvents(id));
  // Without a readable one the worker replays from the start.
  if (!StoredCheckpoint(id, response->mutable_checkpoint())) response->clear_checkpoint();
  *response->mutable_job() = job;
  return grpc::Status::OK;
}

grpc::Status JobManager::ReportWork(const std::string& token, const v1::ReportWorkRequest& request,
                                    v1::ReportWorkResponse* response) {
  std::lock_guard lock(mu_);
  storage::ExecutorJob record;
  const std::string& id = request.job_id();
  if (grpc::Status s = Authorize(id, token, &record); !s.ok()) return s;
  if (request.first_worker_seq() == 0) {
    return {grpc::StatusCode::INVALID_ARGUMENT, "first_worker_seq: worker events count from 1"};
  }
  const std::uint64_t last =
      request.first_worker_seq() + static_cast<std::uint64_t>(request.events_size()) - 1;
  response->set_acknowledged_worker_seq(last);
  v1::Job job;
  if (storage::Status s = storage::JobStore(db_).Get(id, &job); !s.ok()) return ToGrpc(s);
  if (Terminal(job.state())) {
    response->set_cancel(true);  // cancelled (or ended) here: the worker's reports are moot
    return grpc::Status::OK;
  }
  // One transaction per batch: its events and the count of those taken in commit together, so
  // a batch sent again after a lost answer is never taken in twice.
  bool ended = false;
  const storage::Status s = db_->Transaction("taking in the reports of " + id, [&] {
    std::uint64_t seq = request.first_worker_seq();
    for (const auto& e : request.events()) {
      const bool fresh = seq++ > record.reported_seq;
      // Only the end of the run is the worker's to say; RUNNING was set by StartWork.
      const bool own = e.event_case() != v1::JobEvent::kState || Terminal(e.state().state());
      if (fresh && own) {
        if (storage::Status st = IngestLocked(id, e); !st.ok()) return st;
        ended = ended || (e.has_state() && Terminal(e.state().state()));
      }
    }
    // Behind the events it follows; a batch sent again carries the same one.
    if (request.has_checkpoint() && !ended) {
      if (storage::Status c = storage::CheckpointStore(db_).Put(
              id, last_seq_[id], request.checkpoint().simulated_time_s(),
              request.checkpoint().SerializeAsString());
          !c.ok()) {
        return c;
      }
    }
    return storage::ExecutorStore(db_).SetReportedSeq(id, std::max(last, record.reported_seq));
  });
  Publish(s.ok());
  if (!s.ok()) {
    // The worker tries again (UNAVAILABLE), as for a busy database; meanwhile it is reported.
    if (s.code() == storage::Status::Code::kFull) NoteStorageFull(s.message());
    return ToGrpc(s);
  }
  if (storage_fault_) ClearStorageFault();
  response->set_cancel(cancel_requested_.count(id) != 0);
  return grpc::Status::OK;
}

void JobManager::Dispatch() {
  while (true) {
    std::vector<std::string> take;
    {
      std::unique_lock lock(mu_);
      work_cv_.wait_for(lock, options_.slurm_poll_interval,
                        [this] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      take.assign(queue_.begin(), queue_.end());
      queue_.clear();
      for (const auto& [id, attempt] : retry_) take.push_back(id);
    }
    if (!take.empty()) SubmitToSlurm(std::move(take));
    ReconcileWithSlurm();
  }
}

void JobManager::SubmitToSlurm(std::vector<std::string> ids) {
  std::vector<SlurmTask> tasks;
  {
    std::lock_guard lock(mu_);
    for (const auto& id : ids) {
      // A first hand-over, or another attempt after a worker died (the job may be RUNNING).
      const auto retry = retry_.find(id);
      const int attempt = retry != retry_.end() ? retry->second : 1;
      if (retry != retry_.end()) retry_.erase(retry);
      v1::Job job;
      if (!storage::JobStore(db_).Get(id, &job).ok() || Terminal(job.state()) ||
          (attempt == 1 && job.state() != v1::JOB_STATE_QUEUED)) {
        continue;
      }
      // A new token: the worker of an earlier attempt, should it still run, is refused.
      SlurmTask t{id, NewToken()};
      if (storage::Status s =
              storage::ExecutorStore(db_).Put(id, "slurm", t.token, NowMs(), attempt);
          !s.ok()) {
        ChangeState(id, v1::JOB_STATE_FAILED, s.message());
        continue;
      }
      tasks.push_back(std::move(t));
    }
  }
  if (tasks.empty()) return;
  std::vector<std::string> slurm_ids;
  std::string error;
  const bool ok = slurm_->Submit(tasks, &slurm_ids, &error);
  std::vector<std::string> to_cancel;
  {
    std::lock_guard lock(mu_);
    for (size_t i = 0; i < tasks.size(); ++i) {
      const std::string& id = tasks[i].job_id;
      v1::Job job;
      if (!storage::JobStore(db_).Get(id, &job).ok()) continue;
      if (!ok) {
        if (!Terminal(job.state())) ChangeState(id, v1::JOB_STATE_FAILED, error);
        continue;
      }
      storage::ExecutorStore(db_).SetExternalId(id, slurm_ids[i]);
      if (Terminal(job.state())) {
        to_cancel.push_back(slurm_ids[i]);  // cancelled while sbatch ran
        continue;
      }
      handed_.insert(id);
      spdlog::info("job {} handed to Slurm as {}", id, slurm_ids[i]);
    }
  }
  for (const auto& sid : to_cancel) {
    if (!slurm_->Cancel(sid, &error)) spdlog::warn("{}", error);
  }
}

void JobManager::ReconcileWithSlurm() {
  {
    std::lock_guard lock(mu_);
    if (handed_.empty()) return;
  }
  std::map<std::string, SlurmJobStatus> known;
  std::string error;
  if (!slurm_->Query(&known, &error)) {
    spdlog::warn("{}; retrying", error);
    return;
  }
  // A worker reports the end of its job before it exits; give that report a moment to arrive
  // before taking Slurm's word that the worker ended without one.
  constexpr auto kGrace = std::chrono::seconds(3);
  constexpr std::int64_t kUnknownAfterMs = 15000;
  const auto now = std::chrono::steady_clock::now();
  std::lock_guard lock(mu_);
  const std::set<std::string> handed = handed_;
  for (const auto& id : handed) {
    storage::ExecutorJob record;
    v1::Job job;
    if (!storage::ExecutorStore(db_).Get(id, &record).ok() ||
        !storage::JobStore(db_).Get(id, &job).ok() || Terminal(job.state())) {
      handed_.erase(id);
      continue;
    }
    const auto it = known.find(record.external_id);
    std::string what;
    if (it == known.end()) {
      if (NowMs() - record.submitted_at_ms < kUnknownAfterMs) continue;
      what = "Slurm no longer knows its job " + record.external_id;
    } else if (Slurm::Ended(it->second.state)) {
      what = "its Slurm job " + record.external_id + " ended " + it->second.state + " (exit code " +
             it->second.exit_code + ", reason " + it->second.reason + ")";
    } else {
      ended_in_slurm_.erase(id);
      continue;
    }
    const auto first = ended_in_slurm_.emplace(id, now).first->second;
    if (now - first < kGrace) continue;
    ended_in_slurm_.erase(id);
    if (it != known.end() && it->second.state == "CANCELLED") {
      ChangeState(id, v1::JOB_STATE_CANCELLED,
                  "cancelled in Slurm (job " + record.external_id + ")");
    } else if (record.attempt < options_.slurm_max_attempts) {
      // Run it again: the new worker replays the run, skipping the events already stored.
      handed_.erase(id);
      retry_[id] = record.attempt + 1;
      ChangeState(id, job.state(),
                  "the worker stopped before the job ended: " + what +
                      "; running it again (attempt " + std::to_string(record.attempt + 1) + " of " +
                      std::to_string(options_.slurm_max_attempts) + ")");
      work_cv_.notify_all();
    } else {
      ChangeState(id, v1::JOB_STATE_FAILED, "the worker stopped before the job ended: " + what);
    }
  }
}

grpc::Status JobManager::Status(v1::ServerStatus* status) {
  std::lock_guard lock(mu_);
  status->set_executor(options_.executor);
  status->set_workers(UsesSlurm() ? 0u : static_cast<std::uint32_t>(workers_.size()));
  status->set_queue_length(static_cast<std::uint32_t>(queue_.size()));
  std::map<std::string, std::uint32_t> counts;
  if (storage::Status s = storage::JobStore(db_).CountByState(&counts); !s.ok()) return ToGrpc(s);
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
