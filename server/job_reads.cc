#include <algorithm>

#include <google/protobuf/util/time_util.h>

#include "api/jobspec.h"
#include "server/job_manager.h"
#include "server/request_checks.h"
#include "sim/profile/builtin.h"
#include "storage/stores.h"

// The read-only calls (jobs, results, histories, events for watchers) and stored profiles.
namespace wheelwear::server {

grpc::Status JobManager::Get(const std::string& job_id, v1::Job* job) {
  const Reading reading(this);
  return ToGrpcStatus(storage::JobStore(reading.db()).Get(job_id, job));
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
  if (wheelwear::Status s = storage::JobStore(reading.db()).List(f, &jobs); !s.ok()) {
    return ToGrpcStatus(s);
  }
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

grpc::Status JobManager::Result(const std::string& job_id, v1::Result* result) {
  const Reading reading(this);
  storage::Database* const db = reading.db();
  v1::Job job;
  if (wheelwear::Status s = storage::JobStore(db).Get(job_id, &job); !s.ok()) {
    return ToGrpcStatus(s);
  }
  const wheelwear::Status s = storage::ResultStore(db).Get(job_id, result);
  if (s.code() == wheelwear::Status::Code::kNotFound) {
    return {grpc::StatusCode::FAILED_PRECONDITION,
            "job " + job_id + " has no result (it is " + v1::JobStateName(job.state()) + ")"};
  }
  return ToGrpcStatus(s);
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
  if (wheelwear::Status s = storage::JobStore(db).Get(request.job_id(), &job); !s.ok()) {
    return ToGrpcStatus(s);
  }
  std::vector<v1::ProfileSnapshot> snapshots;
  if (wheelwear::Status s = storage::SnapshotStore(db).History(
          request.job_id(), request.wheel(), request.min_distance_m(), request.max_distance_m(),
          &snapshots);
      !s.ok()) {
    return ToGrpcStatus(s);
  }
  history->set_job_id(request.job_id());
  history->set_wheel(request.wheel());
  for (auto& s : snapshots) *history->add_snapshots() = std::move(s);
  return grpc::Status::OK;
}

grpc::Status JobManager::RunEventsOfType(const std::string& job_id, const std::string& type,
                                         const std::string& what, const std::string& when,
                                         std::vector<v1::JobEvent>* events) {
  const Reading reading(this);
  storage::Database* const db = reading.db();
  v1::Job job;
  if (wheelwear::Status s = storage::JobStore(db).Get(job_id, &job); !s.ok()) {
    return ToGrpcStatus(s);
  }
  if (wheelwear::Status s = storage::EventLog(db).ReadOfType(job_id, type, events); !s.ok()) {
    return ToGrpcStatus(s);
  }
  if (events->empty()) {
    return {grpc::StatusCode::FAILED_PRECONDITION, "job " + job_id + " has no " + what +
                                                       " (it is " + v1::JobStateName(job.state()) +
                                                       "; " + when + ")"};
  }
  return grpc::Status::OK;
}

grpc::Status JobManager::TimeHistory(const std::string& job_id,
                                     std::vector<v1::HistoryChunk>* chunks) {
  std::vector<v1::JobEvent> events;
  if (grpc::Status s = RunEventsOfType(job_id, "history", "time history",
                                       "the history comes at the end of the run", &events);
      !s.ok()) {
    return s;
  }
  for (auto& e : events) chunks->push_back(std::move(*e.mutable_history()));
  return grpc::Status::OK;
}

grpc::Status JobManager::WearDepth(const std::string& job_id, std::vector<v1::WearDepth>* depths) {
  std::vector<v1::JobEvent> events;
  if (grpc::Status s = RunEventsOfType(
          job_id, "wear_depth", "wear depth",
          "a wear run's comes at its end; dynamics-only runs, life jobs and runs stored by an "
          "older daemon have none",
          &events);
      !s.ok()) {
    return s;
  }
  for (auto& e : events) depths->push_back(std::move(*e.mutable_wear_depth()));
  return grpc::Status::OK;
}

grpc::Status JobManager::Events(const std::string& job_id, std::uint64_t after,
                                std::chrono::milliseconds wait, bool light,
                                std::vector<EventPtr>* events, bool* ended) {
  constexpr size_t kMaxEvents = 500;
  // What one batch read from storage holds at most: a watcher far behind a wear job holds 1 MiB
  // of copies, not 500 profiles (the recent events in memory are shared, not copied).
  constexpr size_t kMaxStoredBytes = 1 << 20;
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
        if (wheelwear::Status s = storage::JobStore(reading.db()).Get(job_id, &job); !s.ok()) {
          return ToGrpcStatus(s);
        }
        if (wheelwear::Status s = storage::EventLog(reading.db())
                                      .ReadAfter(job_id, after, kMaxEvents, &stored,
                                                 /*with_points=*/!light, kMaxStoredBytes);
            !s.ok()) {
          return ToGrpcStatus(s);
        }
      }
      for (auto& e : stored) {
        auto whole = std::make_shared<const v1::JobEvent>(std::move(e));
        events->push_back(light ? EventHub::Light(whole) : whole);
      }
      if (events->empty() && IsTerminal(job.state())) *ended = true;
    }
    if (!events->empty() || *ended) return grpc::Status::OK;
    if (!hub_.WaitNewer(job_id, after, deadline)) return grpc::Status::OK;
  }
}

std::optional<std::string> JobManager::JobUsingProfile(const std::string& name) {
  for (v1::JobState state : {v1::JOB_STATE_QUEUED, v1::JOB_STATE_RUNNING}) {
    storage::JobFilter f;
    f.state = state;
    f.limit = 100000;
    std::vector<v1::Job> jobs;
    storage::JobStore(db_).List(f, &jobs);
    for (const auto& j : jobs) {
      for (const api::SpecProfile& p : api::SpecProfiles(j.spec())) {
        if (p.ref->ref_case() == v1::ProfileRef::kName && p.ref->name() == name) return j.job_id();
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
  const profile::Profile p =
      api::ProfileFromProto(in, in.kind() == v1::PROFILE_KIND_RAIL ? profile::ProfileKind::kRail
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
  if (wheelwear::Status s = storage::ProfileStore(db_).Put(in, request.overwrite(), NowMs());
      !s.ok()) {
    return ToGrpcStatus(s);
  }
  return ToGrpcStatus(storage::ProfileStore(db_).Get(in.name(), stored));
}

grpc::Status JobManager::GetProfile(const std::string& name, v1::Profile* out) {
  if (auto p = profile::BuiltinProfile(name)) {
    *out = api::ProfileToProto(*p);
    return grpc::Status::OK;
  }
  const Reading reading(this);
  storage::Database* const db = reading.db();
  return ToGrpcStatus(storage::ProfileStore(db).Get(name, out));
}

grpc::Status JobManager::ListProfiles(const v1::ListProfilesRequest& request,
                                      v1::ListProfilesResponse* response) {
  const int size = request.page_size() > 0 ? std::min(request.page_size(), 1000) : 100;
  std::vector<v1::Profile> found;
  const Reading reading(this);
  storage::Database* const db = reading.db();
  if (wheelwear::Status s =
          storage::ProfileStore(db).List(request.kind(), size + 1, request.page_token(), &found);
      !s.ok()) {
    return ToGrpcStatus(s);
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
  return ToGrpcStatus(storage::ProfileStore(db_).Delete(name));
}

}  // namespace wheelwear::server
