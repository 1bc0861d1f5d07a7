#include "storage/stores.h"

#include <cstdio>

#include "storage/statement.h"

namespace wheelwear::storage {
namespace {

using wheelwear::v1::Job;
using wheelwear::v1::JobState;

std::string Hash(const wheelwear::v1::Profile& p) {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a, 64 bit
  auto mix = [&h](const void* data, size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) {
      h ^= b[i];
      h *= 1099511628211ULL;
    }
  };
  for (double y : p.y_m()) mix(&y, sizeof y);
  for (double z : p.z_m()) mix(&z, sizeof z);
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
  return out;
}

const char* KindText(wheelwear::v1::ProfileKind k) {
  return k == wheelwear::v1::PROFILE_KIND_RAIL ? "rail" : "wheel";
}

// A QUEUED job with its labels; the caller holds a transaction.
Status InsertJob(sqlite3* db, const Job& job, std::int64_t now_ms) {
  Statement st(db,
               "INSERT INTO jobs (job_id, client_request_id, state, spec, created_at_ms) "
               "VALUES (?,?,?,?,?)");
  st.Bind(1, job.job_id());
  if (job.client_request_id().empty()) {
    st.BindNull(2);
  } else {
    st.Bind(2, job.client_request_id());
  }
  st.Bind(3, "QUEUED").BindBlob(4, job.spec().SerializeAsString()).Bind(5, now_ms);
  if (Status s = st.Run("creating job " + job.job_id()); !s.ok()) return s;
  for (const auto& [k, v] : job.labels()) {
    Statement l(db, "INSERT INTO job_labels (job_id, key, value) VALUES (?,?,?)");
    l.Bind(1, job.job_id()).Bind(2, k).Bind(3, v);
    if (Status s = l.Run("labelling job " + job.job_id()); !s.ok()) return s;
  }
  return Status::Ok();
}

}  // namespace

// --- profiles ---

Status ProfileStore::Put(const wheelwear::v1::Profile& p, bool overwrite, std::int64_t now_ms) {
  wheelwear::v1::Profile stored = p;
  stored.set_content_hash(Hash(p));
  stored.mutable_created_at()->set_seconds(now_ms / 1000);
  stored.mutable_created_at()->set_nanos(static_cast<int>(now_ms % 1000) * 1000000);
  Statement st(db_->handle(),
               overwrite ? "INSERT OR REPLACE INTO profiles (name, kind, point_count, points, "
                           "content_hash, source, created_at_ms) VALUES (?,?,?,?,?,?,?)"
                         : "INSERT INTO profiles (name, kind, point_count, points, "
                           "content_hash, source, created_at_ms) VALUES (?,?,?,?,?,?,?)");
  st.Bind(1, p.name())
      .Bind(2, KindText(p.kind()))
      .Bind(3, static_cast<std::int64_t>(p.y_m_size()))
      .BindBlob(4, stored.SerializeAsString())
      .Bind(5, stored.content_hash())
      .Bind(6, p.source())
      .Bind(7, now_ms);
  Status s = st.Run("storing profile " + p.name());
  if (s.code() == Status::Code::kAlreadyExists) {
    return Status::Error(Status::Code::kAlreadyExists, "a profile named " + p.name() + " exists");
  }
  return s;
}

Status ProfileStore::Get(const std::string& name, wheelwear::v1::Profile* out) {
  Statement st(db_->handle(), "SELECT points FROM profiles WHERE name = ?");
  if (!st.prepared().ok()) return st.prepared();
  st.Bind(1, name);
  const int rc = st.Step();
  if (rc == SQLITE_DONE) return Status::Error(Status::Code::kNotFound, "no profile named " + name);
  if (rc != SQLITE_ROW) return SqliteStatus(db_->handle(), rc, "reading profile " + name);
  if (!out->ParseFromString(st.Blob(0))) return NotParsed("profile " + name);
  return Status::Ok();
}

Status ProfileStore::List(wheelwear::v1::ProfileKind kind, int limit, const std::string& after,
                          std::vector<wheelwear::v1::Profile>* out) {
  Statement st(db_->handle(),
               "SELECT name, kind, point_count, content_hash, source, created_at_ms FROM profiles "
               "WHERE name > ? AND (? = '' OR kind = ?) ORDER BY name LIMIT ?");
  if (!st.prepared().ok()) return st.prepared();
  const std::string k = kind == wheelwear::v1::PROFILE_KIND_UNSPECIFIED ? "" : KindText(kind);
  st.Bind(1, after).Bind(2, k).Bind(3, k).Bind(4, static_cast<std::int64_t>(limit));
  int rc;
  while ((rc = st.Step()) == SQLITE_ROW) {
    wheelwear::v1::Profile p;
    p.set_name(st.Text(0));
    p.set_kind(st.Text(1) == "rail" ? wheelwear::v1::PROFILE_KIND_RAIL
                                    : wheelwear::v1::PROFILE_KIND_WHEEL);
    p.set_content_hash(st.Text(3));
    p.set_source(st.Text(4));
    p.mutable_created_at()->set_seconds(st.Int(5) / 1000);
    out->push_back(std::move(p));
  }
  return rc == SQLITE_DONE ? Status::Ok() : SqliteStatus(db_->handle(), rc, "listing profiles");
}

Status ProfileStore::Delete(const std::string& name) {
  Statement st(db_->handle(), "DELETE FROM profiles WHERE name = ?");
  st.Bind(1, name);
  if (Status s = st.Run("deleting profile " + name); !s.ok()) return s;
  if (sqlite3_changes(db_->handle()) == 0) {
    return Status::Error(Status::Code::kNotFound, "no profile named " + name);
  }
  return Status::Ok();
}

// --- jobs ---

Status JobStore::Create(const Job& job, std::int64_t now_ms, Job* existing) {
  if (!job.client_request_id().empty()) {
    Statement st(db_->handle(), "SELECT job_id FROM jobs WHERE client_request_id = ?");
    st.Bind(1, job.client_request_id());
    if (st.Step() == SQLITE_ROW) {
      const std::string id = st.Text(0);
      if (existing != nullptr) {
        if (Status s = Get(id, existing); !s.ok()) return s;
      }
      return Status::Error(Status::Code::kAlreadyExists,
                           "client request id " + job.client_request_id() + " made job " + id);
    }
  }
  return db_->Transaction("creating job " + job.job_id(),
                          [&]() -> Status { return InsertJob(db_->handle(), job, now_ms); });
}

namespace {

wheelwear::v1::JobState StateOf(const std::string& s) {
  for (int v = wheelwear::v1::JOB_STATE_QUEUED; v <= wheelwear::v1::JOB_STATE_STOPPED; ++v) {
    if (s == JobStateName(static_cast<JobState>(v))) return static_cast<JobState>(v);
  }
  return wheelwear::v1::JOB_STATE_UNSPECIFIED;
}

void SetTime(std::int64_t ms, google::protobuf::Timestamp* t) {
  t->set_seconds(ms / 1000);
  t->set_nanos(static_cast<int>(ms % 1000) * 1000000);
}

constexpr const char* kJobColumns =
    "job_id, client_request_id, state, spec, error, progress, created_at_ms, started_at_ms, "
    "finished_at_ms, stored_bytes";

Status ReadJob(sqlite3* db, Statement& st, Job* job) {
  job->set_job_id(st.Text(0));
  job->set_client_request_id(st.Text(1));
  job->set_state(StateOf(st.Text(2)));
  if (!job->mutable_spec()->ParseFromString(st.Blob(3))) return NotParsed("job " + job->job_id());
  job->set_error(st.Text(4));
  job->set_progress(st.Double(5));
  SetTime(st.Int(6), job->mutable_created_at());
  if (!st.IsNull(7)) SetTime(st.Int(7), job->mutable_started_at());
  if (!st.IsNull(8)) SetTime(st.Int(8), job->mutable_finished_at());
  job->set_stored_bytes(static_cast<std::uint64_t>(st.Int(9)));
  Statement l(db, "SELECT key, value FROM job_labels WHERE job_id = ?");
  l.Bind(1, job->job_id());
  while (l.Step() == SQLITE_ROW) (*job->mutable_labels())[l.Text(0)] = l.Text(1);
  return Status::Ok();
}

}  // namespace

Status JobStore::Get(const std::string& job_id, Job* out) {
  const std::string sql = std::string("SELECT ") + kJobColumns + " FROM jobs WHERE job_id = ?";
  Statement st(db_->handle(), sql.c_str());
  if (!st.prepared().ok()) return st.prepared();
  st.Bind(1, job_id);
  const int rc = st.Step();
  if (rc == SQLITE_DONE) return Status::Error(Status::Code::kNotFound, "no job " + job_id);
  if (rc != SQLITE_ROW) return SqliteStatus(db_->handle(), rc, "reading job " + job_id);
  return ReadJob(db_->handle(), st, out);
}

Status JobStore::SetState(const std::string& job_id, JobState state, const std::string& error,
                          std::int64_t now_ms) {
  const bool running = state == wheelwear::v1::JOB_STATE_RUNNING;
  const bool terminal = state != wheelwear::v1::JOB_STATE_QUEUED && !running;
  Statement st(db_->handle(),
               "UPDATE jobs SET state = ?, error = ?, "
               "started_at_ms = CASE WHEN ? THEN ? ELSE started_at_ms END, "
               "finished_at_ms = CASE WHEN ? THEN ? ELSE finished_at_ms END WHERE job_id = ?");
  st.Bind(1, JobStateName(state))
      .Bind(2, error)
      .Bind(3, static_cast<std::int64_t>(running))
      .Bind(4, now_ms)
      .Bind(5, static_cast<std::int64_t>(terminal))
      .Bind(6, now_ms)
      .Bind(7, job_id);
  if (Status s = st.Run("updating job " + job_id); !s.ok()) return s;
  if (sqlite3_changes(db_->handle()) == 0) {
    return Status::Error(Status::Code::kNotFound, "no job " + job_id);
  }
  return Status::Ok();
}

Status JobStore::SetProgress(const std::string& job_id, double progress) {
  Statement st(db_->handle(), "UPDATE jobs SET progress = ? WHERE job_id = ?");
  st.Bind(1, progress).Bind(2, job_id);
  return st.Run("updating job " + job_id);
}

Status JobStore::List(const JobFilter& f, std::vector<Job>* out) {
  // In the order the jobs were made: jobs made in the same millisecond (a sweep's, or quick
  // submissions) by their rowid, which SQLite hands out increasing (the daemon never vacuums),
  // not by their random ids.
  std::string sql = std::string("SELECT ") + kJobColumns +
                    " FROM jobs j WHERE created_at_ms > ? AND (? = '' OR state = ?)"
                    " AND (? = '' OR (created_at_ms, j.rowid) > (SELECT created_at_ms, rowid FROM"
                    " jobs WHERE job_id = ?))";
  for (size_t i = 0; i < f.labels.size(); ++i) {
    sql +=
        " AND EXISTS (SELECT 1 FROM job_labels l WHERE l.job_id = j.job_id AND l.key = ? AND "
        "l.value = ?)";
  }
  sql += " ORDER BY created_at_ms, j.rowid LIMIT ?";
  Statement st(db_->handle(), sql.c_str());
  if (!st.prepared().ok()) return st.prepared();
  const std::string state =
      f.state == wheelwear::v1::JOB_STATE_UNSPECIFIED ? "" : JobStateName(f.state);
  st.Bind(1, f.created_after_ms).Bind(2, state).Bind(3, state);
  st.Bind(4, f.after_job_id).Bind(5, f.after_job_id);
  int i = 6;
  for (const auto& [k, v] : f.labels) {
    st.Bind(i, k);
    st.Bind(i + 1, v);
    i += 2;
  }
  st.Bind(i, static_cast<std::int64_t>(f.limit));
  int rc;
  while ((rc = st.Step()) == SQLITE_ROW) {
    Job job;
    if (Status s = ReadJob(db_->handle(), st, &job); !s.ok()) return s;
    out->push_back(std::move(job));
  }
  return rc == SQLITE_DONE ? Status::Ok() : SqliteStatus(db_->handle(), rc, "listing jobs");
}

Status JobStore::StoredBytes(const std::string& job_id, std::int64_t* bytes) {
  Statement st(db_->handle(), "SELECT stored_bytes FROM jobs WHERE job_id = ?");
  st.Bind(1, job_id);
  const int rc = st.Step();
  if (rc == SQLITE_DONE) return Status::Error(Status::Code::kNotFound, "no job " + job_id);
  if (rc != SQLITE_ROW) return SqliteStatus(db_->handle(), rc, "reading job " + job_id);
  *bytes = st.Int(0);
  return Status::Ok();
}

Status JobStore::CountByState(std::map<std::string, std::uint32_t>* out) {
  Statement st(db_->handle(), "SELECT state, count(*) FROM jobs GROUP BY state");
  int rc;
  while ((rc = st.Step()) == SQLITE_ROW) (*out)[st.Text(0)] = static_cast<std::uint32_t>(st.Int(1));
  return rc == SQLITE_DONE ? Status::Ok() : SqliteStatus(db_->handle(), rc, "counting jobs");
}

Status JobStore::Delete(const std::string& job_id) {
  Statement st(db_->handle(), "DELETE FROM jobs WHERE job_id = ?");
  st.Bind(1, job_id);
  if (Status s = st.Run("deleting job " + job_id); !s.ok()) return s;
  if (sqlite3_changes(db_->handle()) == 0) {
    return Status::Error(Status::Code::kNotFound, "no job " + job_id);
  }
  return Status::Ok();
}

// --- results, checkpoints ---

Status ResultStore::Put(const std::string& job_id, const wheelwear::v1::Result& r) {
  Statement st(db_->handle(), "INSERT OR REPLACE INTO results (job_id, result) VALUES (?,?)");
  st.Bind(1, job_id).BindBlob(2, r.SerializeAsString());
  return st.Run("storing the result of " + job_id);
}

Status ResultStore::Get(const std::string& job_id, wheelwear::v1::Result* out) {
  Statement st(db_->handle(), "SELECT result FROM results WHERE job_id = ?");
  st.Bind(1, job_id);
  const int rc = st.Step();
  if (rc == SQLITE_DONE) return Status::Error(Status::Code::kNotFound, "no result for " + job_id);
  if (rc != SQLITE_ROW) return SqliteStatus(db_->handle(), rc, "reading the result of " + job_id);
  if (!out->ParseFromString(st.Blob(0))) return NotParsed("result of " + job_id);
  return Status::Ok();
}

Status CheckpointStore::Put(const std::string& job_id, std::uint64_t last_seq, double t,
                            const std::string& state) {
  Statement st(db_->handle(),
               "INSERT OR REPLACE INTO checkpoints (job_id, last_seq, simulated_time_s, state) "
               "VALUES (?,?,?,?)");
  st.Bind(1, job_id).Bind(2, static_cast<std::int64_t>(last_seq)).Bind(3, t).BindBlob(4, state);
  return st.Run("checkpointing " + job_id);
}

Status CheckpointStore::Delete(const std::string& job_id) {
  Statement st(db_->handle(), "DELETE FROM checkpoints WHERE job_id = ?");
  st.Bind(1, job_id);
  return st.Run("deleting the checkpoint of " + job_id);
}

Status CheckpointStore::Get(const std::string& job_id, std::uint64_t* last_seq, double* t,
                            std::string* state) {
  Statement st(db_->handle(),
               "SELECT last_seq, simulated_time_s, state FROM checkpoints WHERE job_id = ?");
  st.Bind(1, job_id);
  const int rc = st.Step();
  if (rc == SQLITE_DONE) {
    return Status::Error(Status::Code::kNotFound, "no checkpoint of " + job_id);
  }
  if (rc != SQLITE_ROW) {
    return SqliteStatus(db_->handle(), rc, "reading the checkpoint of " + job_id);
  }
  *last_seq = static_cast<std::uint64_t>(st.Int(0));
  *t = st.Double(1);
  *state = st.Blob(2);
  return Status::Ok();
}

// --- sweeps ---

Status SweepStore::Create(const std::string& sweep_id,
                          const wheelwear::v1::SubmitSweepRequest& request,
                          const std::vector<Job>& jobs, std::int64_t now_ms,
                          std::string* existing_sweep_id) {
  if (!request.client_request_id().empty()) {
    Statement st(db_->handle(), "SELECT sweep_id FROM sweeps WHERE client_request_id = ?");
    st.Bind(1, request.client_request_id());
    if (st.Step() == SQLITE_ROW) {
      if (existing_sweep_id != nullptr) *existing_sweep_id = st.Text(0);
      return Status::Error(
          Status::Code::kAlreadyExists,
          "client request id " + request.client_request_id() + " made sweep " + st.Text(0));
    }
  }
  // All or nothing: a sweep is never stored with part of its jobs.
  return db_->Transaction("creating sweep " + sweep_id, [&]() -> Status {
    Statement st(db_->handle(),
                 "INSERT INTO sweeps (sweep_id, client_request_id, request, created_at_ms) "
                 "VALUES (?,?,?,?)");
    st.Bind(1, sweep_id);
    if (request.client_request_id().empty()) {
      st.BindNull(2);
    } else {
      st.Bind(2, request.client_request_id());
    }
    st.BindBlob(3, request.SerializeAsString()).Bind(4, now_ms);
    if (Status s = st.Run("creating sweep " + sweep_id); !s.ok()) return s;
    std::int64_t position = 0;
    for (const Job& job : jobs) {
      if (Status s = InsertJob(db_->handle(), job, now_ms); !s.ok()) return s;
      Statement j(db_->handle(),
                  "INSERT INTO sweep_jobs (sweep_id, position, job_id) VALUES (?,?,?)");
      j.Bind(1, sweep_id).Bind(2, position++).Bind(3, job.job_id());
      if (Status s = j.Run("adding a job to sweep " + sweep_id); !s.ok()) return s;
    }
    return Status::Ok();
  });
}

Status SweepStore::Get(const std::string& sweep_id, wheelwear::v1::SubmitSweepRequest* request,
                       std::int64_t* created_at_ms, std::vector<std::string>* job_ids) {
  Statement st(db_->handle(), "SELECT request, created_at_ms FROM sweeps WHERE sweep_id = ?");
  st.Bind(1, sweep_id);
  const int rc = st.Step();
  if (rc == SQLITE_DONE) return Status::Error(Status::Code::kNotFound, "no sweep " + sweep_id);
  if (rc != SQLITE_ROW) return SqliteStatus(db_->handle(), rc, "reading sweep " + sweep_id);
  if (!request->ParseFromString(st.Blob(0))) return NotParsed("sweep " + sweep_id);
  *created_at_ms = st.Int(1);
  Statement j(db_->handle(), "SELECT job_id FROM sweep_jobs WHERE sweep_id = ? ORDER BY position");
  j.Bind(1, sweep_id);
  int jrc;
  while ((jrc = j.Step()) == SQLITE_ROW) job_ids->push_back(j.Text(0));
  return jrc == SQLITE_DONE ? Status::Ok()
                            : SqliteStatus(db_->handle(), jrc, "reading sweep " + sweep_id);
}

// --- executors ---

Status ExecutorStore::Put(const std::string& job_id, const std::string& executor,
                          const std::string& token, std::int64_t now_ms, int attempt) {
  Statement st(db_->handle(),
               "INSERT OR REPLACE INTO executor_jobs (job_id, executor, token, submitted_at_ms, "
               "attempt) VALUES (?,?,?,?,?)");
  st.Bind(1, job_id).Bind(2, executor).Bind(3, token).Bind(4, now_ms);
  st.Bind(5, static_cast<std::int64_t>(attempt));
  return st.Run("handing job " + job_id + " to " + executor);
}

Status ExecutorStore::SetExternalId(const std::string& job_id, const std::string& external_id) {
  Statement st(db_->handle(), "UPDATE executor_jobs SET external_id = ? WHERE job_id = ?");
  st.Bind(1, external_id).Bind(2, job_id);
  return st.Run("recording the executor's id of " + job_id);
}

Status ExecutorStore::SetReportedSeq(const std::string& job_id, std::uint64_t seq) {
  Statement st(db_->handle(), "UPDATE executor_jobs SET reported_seq = ? WHERE job_id = ?");
  st.Bind(1, static_cast<std::int64_t>(seq)).Bind(2, job_id);
  return st.Run("recording the reports of " + job_id);
}

Status ExecutorStore::Get(const std::string& job_id, ExecutorJob* out) {
  Statement st(db_->handle(),
               "SELECT executor, external_id, token, reported_seq, submitted_at_ms, attempt "
               "FROM executor_jobs WHERE job_id = ?");
  st.Bind(1, job_id);
  const int rc = st.Step();
  if (rc == SQLITE_DONE) {
    return Status::Error(Status::Code::kNotFound, "job " + job_id + " has no executor record");
  }
  if (rc != SQLITE_ROW) return SqliteStatus(db_->handle(), rc, "reading executor of " + job_id);
  out->job_id = job_id;
  out->executor = st.Text(0);
  out->external_id = st.Text(1);
  out->token = st.Text(2);
  out->reported_seq = static_cast<std::uint64_t>(st.Int(3));
  out->submitted_at_ms = st.Int(4);
  out->attempt = static_cast<int>(st.Int(5));
  return Status::Ok();
}

}  // namespace wheelwear::storage
