#include <algorithm>
#include <thread>

#include <google/protobuf/util/time_util.h>
#include <spdlog/spdlog.h>

#include "server/job_manager.h"
#include "server/request_checks.h"
#include "storage/stores.h"

// The lifecycle's storing of events: each event stored with what it carries and then published
// (EventHub), the batches of the event writer, and a full disk.
namespace wheelwear::server {

wheelwear::Status JobManager::Emit(const std::string& job_id, v1::JobEvent event) {
  event.set_seq(++last_seq_[job_id]);
  *event.mutable_time() = google::protobuf::util::TimeUtil::MillisecondsToTimestamp(NowMs());
  if (wheelwear::Status s = storage::EventLog(db_).Append(job_id, {event}); !s.ok()) {
    storage::EventLog(db_).LastSeq(job_id, &last_seq_[job_id]);  // no gap for the next one
    return wheelwear::Status::Error(s.code(), "job " + job_id + ": " + s.message());
  }
  if (db_->in_transaction()) {
    hub_.Stage(job_id, std::move(event));  // published at the commit
  } else {
    hub_.Add(job_id, std::move(event));
  }
  return wheelwear::Status::Ok();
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
    if (IsTerminal(state)) storage_failed_.erase(id);
    spdlog::info("job {} {}{}", id, v1::JobStateName(state),
                 e->state().reason().empty() ? "" : ": " + e->state().reason());
    v1::Job job;
    if (IsTerminal(state) && storage::JobStore(db_).Get(id, &job).ok()) {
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
    if (!storage::EventLog(db_).ReadAfter(id, after, 1000, &page, /*with_points=*/false).ok() ||
        page.empty()) {
      break;
    }
    for (const auto& e : page) {
      // A run's events carry their place (wear depths too); a state or result has none, and a
      // build before run_index stored a run's progress, snapshots and history without one.
      if (e.run_index() == 0 && !e.has_progress() && !e.has_snapshot() && !e.has_history()) {
        continue;
      }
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
    std::erase_if(*batch, [&](storage::EventWriter::Item& item) {
      return !item.checkpoint && !KeepOfFailed(item.job_id, &item.event);
    });
    const wheelwear::Status s = db_->Transaction(
        "writing " + std::to_string(batch->size()) + " events of running jobs", [&] {
          for (const auto& item : *batch) {
            if (!item.checkpoint) {
              if (wheelwear::Status e = IngestLocked(item.job_id, item.event); !e.ok()) return e;
              continue;
            }
            // Behind every event before it: a resumed run makes none of those again.
            if (wheelwear::Status c = storage::CheckpointStore(db_).Put(
                    item.job_id, last_seq_[item.job_id], item.checkpoint->simulated_time_s(),
                    item.checkpoint->SerializeAsString());
                !c.ok()) {
              return c;
            }
          }
          return wheelwear::Status::Ok();
        });
    Publish(s.ok());
    if (s.ok()) {
      if (storage_fault_) ClearStorageFault();
      return;
    }
    const bool full = s.code() == wheelwear::Status::Code::kFull;
    if ((!full && s.code() != wheelwear::Status::Code::kBusy) || (stopping_ && attempt >= 3)) {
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

wheelwear::Status JobManager::Ingest(const std::string& id, const v1::JobEvent& e) {
  // The event and what it carries commit together: a crash leaves both or neither.
  wheelwear::Status s =
      db_->Transaction("taking in an event of " + id, [&] { return IngestLocked(id, e); });
  Publish(s.ok());
  if (!s.ok()) spdlog::error("{}", s.message());
  return s;
}

bool JobManager::KeepOfFailed(const std::string& id, v1::JobEvent* e) const {
  const auto failed = storage_failed_.find(id);
  if (failed == storage_failed_.end()) return true;
  // Of a job failed for want of space (or past its quota) only its end is stored, and as that
  // failure.
  if (!e->has_state() || !IsTerminal(e->state().state())) return false;
  e->mutable_state()->set_state(v1::JOB_STATE_FAILED);
  e->mutable_state()->set_reason(failed->second);
  return true;
}

wheelwear::Status JobManager::IngestLocked(const std::string& id, const v1::JobEvent& in) {
  v1::JobEvent failed_end;  // a worker's end of a failed job, as that failure
  const v1::JobEvent* event = &in;
  if (storage_failed_.count(id) != 0) {
    failed_end = in;
    if (!KeepOfFailed(id, &failed_end)) return wheelwear::Status::Ok();
    event = &failed_end;
  }
  const v1::JobEvent& e = *event;
  // Every store's answer is checked: an event is never committed without what it carries (a
  // full disk fails one statement and leaves the transaction open). A snapshot's points are
  // stored by the event log, once.
  wheelwear::Status s;
  switch (e.event_case()) {
    case v1::JobEvent::kProgress:
      s = storage::JobStore(db_).SetProgress(id, e.progress().fraction());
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
      if (s.ok() && IsTerminal(state)) {
        cancel_requested_.erase(id);
        executor_->Ended(id);
        storage::CheckpointStore(db_).Delete(id);  // ended: nothing to resume
      }
      break;
    }
    default:
      break;
  }
  if (!s.ok()) return s;
  if (s = Emit(id, e); !s.ok()) return s;
  CheckJobQuota(id);
  return wheelwear::Status::Ok();
}

void JobManager::CheckJobQuota(const std::string& id) {
  if (options_.max_job_bytes == 0 || storage_failed_.count(id) != 0) return;
  std::int64_t bytes = 0;
  if (!storage::JobStore(db_).StoredBytes(id, &bytes).ok() ||
      static_cast<std::uint64_t>(bytes) <= options_.max_job_bytes) {
    return;
  }
  const std::string reason = "storage quota reached: the job has stored " + std::to_string(bytes) +
                             " bytes, more than --max-job-bytes " +
                             std::to_string(options_.max_job_bytes);
  spdlog::error("job {}: failing it: {}", id, reason);
  storage_failed_.emplace(id, reason);
  interrupts_.fetch_add(1);  // its run stops at its next report (a Slurm worker is told to stop)
}

void JobManager::ChangeState(const std::string& id, v1::JobState state, const std::string& reason) {
  v1::JobEvent e;
  e.mutable_state()->set_state(state);
  e.mutable_state()->set_reason(reason);
  Ingest(id, e);
}

}  // namespace wheelwear::server
