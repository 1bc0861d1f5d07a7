#include "server/watch_reactor.h"

#include <chrono>

namespace wheelwear::server {
WatchReactor::WatchReactor(JobManager* jobs, const v1::WatchJobRequest& request,
                           const grpc::Status& refused)
    : jobs_(jobs),
      hub_(jobs->hub()),
      job_id_(request.job_id()),
      light_(request.omit_profile_points()),
      shared_(std::make_shared<Shared>()),
      after_(request.after_seq()) {
  shared_->reactor = this;
  if (!refused.ok()) {
    finished_ = true;
    Finish(refused);
    return;
  }
  Next();
}

// One step at a time, decided under the lock and done outside it (a read of storage, a write,
// the finish), so that no lock is held across a call into gRPC or the lifecycle.
void WatchReactor::Next() {
  while (true) {
    std::uint64_t after = 0;
    bool write = false;
    {
      std::lock_guard lock(shared_->mu);
      if (finished_ || writing_ || reading_ || subscription_ != 0) return;
      if (cancelled_) {
        finished_ = true;
        break;
      }
      if (!pending_.empty()) {
        current_ = std::move(pending_.front());
        pending_.pop_front();
        after_ = current_->seq();
        writing_ = write = true;
      } else {
        reading_ = true;
        after = after_;
      }
    }
    if (write) {
      // One write in flight; OnWriteDone goes on. current_ stays untouched until then.
      StartWrite(current_.get());
      return;
    }
    std::vector<JobManager::EventPtr> events;
    bool ended = false;
    const grpc::Status s =
        jobs_->Events(job_id_, after, std::chrono::milliseconds(0), light_, &events, &ended);
    std::lock_guard lock(shared_->mu);
    reading_ = false;
    if (!s.ok() || (events.empty() && ended)) {
      finished_ = true;
      end_ = s;
      break;
    }
    pending_.assign(events.begin(), events.end());
    if (!pending_.empty() || cancelled_) continue;  // write, or finish (cancelled meanwhile)
    // Caught up: the hub wakes the reactor when the job's next event is published.
    std::weak_ptr<Shared> weak = shared_;
    subscription_ = hub_->Subscribe(job_id_, after_, [weak] {
      const std::shared_ptr<Shared> shared = weak.lock();
      if (shared == nullptr) return;
      WatchReactor* reactor = nullptr;
      {
        std::lock_guard woken(shared->mu);
        reactor = shared->reactor;
        if (reactor != nullptr) reactor->subscription_ = 0;
      }
      if (reactor != nullptr) reactor->Next();
    });
    if (subscription_ != 0) return;
    if (hub_->closed()) {
      finished_ = true;
      end_ = {grpc::StatusCode::UNAVAILABLE,
              "the daemon is stopping; watch again after seq " + std::to_string(after_)};
      break;
    }
    // Else something newer was published meanwhile: read again.
  }
  Finish(end_);
}

void WatchReactor::OnWriteDone(bool ok) {
  {
    std::lock_guard lock(shared_->mu);
    writing_ = false;
    current_.reset();
    if (!ok) {  // the stream is broken: the watcher went away
      cancelled_ = true;
      end_ = {grpc::StatusCode::CANCELLED, "the watcher went away"};
    }
  }
  Next();
}

void WatchReactor::OnCancel() {
  std::uint64_t subscription = 0;
  {
    std::lock_guard lock(shared_->mu);
    cancelled_ = true;
    end_ = {grpc::StatusCode::CANCELLED, "the watcher went away"};
    subscription = subscription_;
    subscription_ = 0;
  }
  if (subscription != 0) hub_->Unsubscribe(subscription);
  Next();  // finishes unless a write or a read is in flight, whose end finishes
}

void WatchReactor::OnDone() {
  std::uint64_t subscription = 0;
  {
    std::lock_guard lock(shared_->mu);
    shared_->reactor = nullptr;
    subscription = subscription_;
  }
  if (subscription != 0) hub_->Unsubscribe(subscription);
  delete this;
}

}  // namespace wheelwear::server
