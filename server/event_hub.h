// The events of running jobs as watchers see them: the most recent ones of each job in memory,
// published only once stored, and the waiting of watchers for the next one. It knows nothing of
// storage or of job states beyond "this event ends its job": the job lifecycle stores an event,
// then publishes it here (staged inside a transaction, published at its commit); a watcher reads
// here first and falls back to storage for what memory no longer holds.
//
// Its own lock, never held while calling out: publishing costs the writer a few map operations,
// and a slow watcher holds nobody up (it takes shared pointers and sends outside the lock).
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "base/thread_annotations.h"
#include "wheelwear/v1/job.pb.h"

namespace wheelwear::server {

class EventHub {
 public:
  using EventPtr = std::shared_ptr<const v1::JobEvent>;
  struct Limits {
    size_t events_per_job = 1024;  // recent events kept per job at most
    size_t bytes_per_job = 4 << 20;
  };
  explicit EventHub(Limits limits);
  EventHub() : EventHub(Limits{}) {}

  // An event stored inside a transaction that has not committed yet.
  void Stage(const std::string& job_id, v1::JobEvent event) TSA_EXCLUDES(mu_);
  // The transaction's end: committed, its staged events are published (in order) and watchers
  // woken; rolled back, they are dropped, and the jobs' recent events too (the caller reads
  // their sequence numbers again). Returns the staged events, for the caller's bookkeeping.
  std::vector<std::pair<std::string, EventPtr>> Publish(bool committed) TSA_EXCLUDES(mu_);
  // An event stored on its own (no transaction), published at once.
  void Add(const std::string& job_id, v1::JobEvent event) TSA_EXCLUDES(mu_);

  // The published events of a job after `after_seq` (at most `max`), when memory reaches back
  // that far: true, with `out` possibly empty (nothing newer yet). False when the caller must
  // read storage (an ended job, or events older than memory holds). `light`: snapshots without
  // their points (made once, shared by every light watcher).
  bool Recent(const std::string& job_id, std::uint64_t after_seq, bool light, size_t max,
              std::vector<EventPtr>* out) TSA_EXCLUDES(mu_);
  // Waits until an event of the job after `after_seq` is published, the deadline passes or the
  // hub closes. True when there is such an event.
  bool WaitNewer(const std::string& job_id, std::uint64_t after_seq,
                 std::chrono::steady_clock::time_point deadline) TSA_EXCLUDES(mu_);
  // A one-shot notification for watchers without a thread of their own (the callback API):
  // `notify` is called, on the publishing thread and without the hub's lock, once an event of
  // the job after `after_seq` is published, or at Close. Returns 0 without registering when
  // such an event is published already (the caller reads it now) or the hub is closed (see
  // closed()); else an id for Unsubscribe.
  std::uint64_t Subscribe(const std::string& job_id, std::uint64_t after_seq,
                          std::function<void()> notify) TSA_EXCLUDES(mu_);
  // Drops a subscription not yet notified (a watcher that went away).
  void Unsubscribe(std::uint64_t id) TSA_EXCLUDES(mu_);
  bool closed() TSA_EXCLUDES(mu_);
  size_t subscriptions() TSA_EXCLUDES(mu_);

  // The newest seq published of a job (0: none).
  std::uint64_t LatestSeq(const std::string& job_id) TSA_EXCLUDES(mu_);
  // A deleted job: nothing of it is kept.
  void Forget(const std::string& job_id) TSA_EXCLUDES(mu_);
  // Releases every waiter, now and later (the daemon is stopping).
  void Close() TSA_EXCLUDES(mu_);

  // Memory held, for status and tests.
  size_t jobs_held() TSA_EXCLUDES(mu_);

  // A snapshot event without its points, a wear-depth event without its values (the event itself
  // when it is neither).
  static EventPtr Light(const EventPtr& whole);

 private:
  struct RecentEvents {
    std::deque<std::pair<EventPtr, EventPtr>> events;  // whole, light (null until asked for)
    size_t bytes = 0;
  };
  void Remember(const std::string& job_id, EventPtr event) TSA_REQUIRES(mu_);
  // The subscriptions a publication of these jobs answers, taken out of the map.
  std::vector<std::function<void()>> Due(const std::vector<std::string>& job_ids) TSA_REQUIRES(mu_);

  struct Subscription {
    std::string job_id;
    std::uint64_t after_seq = 0;
    std::function<void()> notify;
  };

  const Limits limits_;
  base::Mutex mu_;
  base::CondVar published_;
  // Jobs that have not ended; an ended job's events are read from storage.
  std::map<std::string, RecentEvents> recent_ TSA_GUARDED_BY(mu_);
  std::map<std::string, std::uint64_t> latest_ TSA_GUARDED_BY(mu_);
  std::vector<std::pair<std::string, v1::JobEvent>> staged_ TSA_GUARDED_BY(mu_);
  bool closed_ TSA_GUARDED_BY(mu_) = false;
  std::map<std::uint64_t, Subscription> subscriptions_ TSA_GUARDED_BY(mu_);
  std::uint64_t next_subscription_ TSA_GUARDED_BY(mu_) = 1;
};

}  // namespace wheelwear::server
