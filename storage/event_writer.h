// The one writer of running jobs' events. Producers (the simulations) append to a bounded queue
// and go on; one thread takes everything that has gathered while it wrote the last batch and
// hands it to `commit` as one batch, which the owner writes in one transaction. So a slow disk
// delays the writes, not the runs, and the slower the disk the bigger the batches. (Waiting on
// purpose for batches to gather was measured: it saved nothing, bench/daemon_bench.)
//
// The bound (max_events and max_bytes) and what happens when it is reached:
//   - a progress event replaces the same job's queued progress event when nothing of that job
//     follows it in the queue (coalesced: the newer one wins; watchers miss an intermediate
//     progress report, never its latest state);
//   - every other event (snapshot, history, result, state change) and a progress event that cannot
//     be coalesced waits for room: these are never dropped, and the producer is held back instead.
// Events of one job are committed in the order they were appended.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "wheelwear/v1/job.pb.h"

namespace wheelwear::storage {

struct EventWriterOptions {
  size_t max_events = 1024;       // queued and not yet taken by the writer
  size_t max_bytes = 64u << 20;   // their serialized size
  size_t max_batch_events = 512;  // per commit
};

struct EventWriterStats {
  std::uint64_t appended = 0;   // Append calls
  std::uint64_t coalesced = 0;  // progress events merged into a queued one
  std::uint64_t batches = 0;    // commits
  std::uint64_t committed = 0;  // events commit stored
  std::uint64_t dropped = 0;    // events commit could not store (and took out of its batch)
  size_t queued = 0;            // now
  size_t max_queued = 0;        // the most ever queued at once
  double waited_s = 0;          // producers' total time waiting for room
};

class EventWriter {
 public:
  struct Item {
    std::string job_id;
    wheelwear::v1::JobEvent event;  // unless it is a checkpoint
    std::shared_ptr<const wheelwear::v1::EngineCheckpoint> checkpoint;
    std::uint64_t ticket = 0;  // the order of appending, from 1
    size_t bytes = 0;          // serialized, counted against the bound
  };
  // Writes one batch (in queue order); called on the writer's thread, one batch at a time. On
  // return the batch holds what was stored: an item it could not store is taken out of it
  // (counted as dropped), so that the figures never count a lost event as written.
  using Commit = std::function<void(std::vector<Item>* batch)>;

  explicit EventWriter(Commit commit, EventWriterOptions options = {});
  ~EventWriter();  // Stop()
  EventWriter(const EventWriter&) = delete;
  EventWriter& operator=(const EventWriter&) = delete;

  // Queues one event of `job_id`, waiting for room when the queue is full (see above). Returns
  // its ticket for WaitCommitted (a coalesced event shares the ticket of the one it replaced).
  std::uint64_t Append(std::string job_id, wheelwear::v1::JobEvent event);
  // Queues a checkpoint of the job's engine, behind its events so far.
  std::uint64_t Append(std::string job_id,
                       std::shared_ptr<const wheelwear::v1::EngineCheckpoint> checkpoint);
  // Returns once every event with a ticket up to `ticket` has been through commit.
  void WaitCommitted(std::uint64_t ticket);
  // Commits what is queued and stops the thread; later Appends are committed on the caller's
  // thread at once.
  void Stop();
  EventWriterStats stats() const;

 private:
  void Run();
  std::uint64_t Add(Item item);

  Commit commit_;
  EventWriterOptions options_;
  mutable std::mutex mu_;
  std::condition_variable work_cv_;  // the writer: something to do
  std::condition_variable room_cv_;  // producers: room, or commits done
  std::deque<Item> queue_;
  size_t queued_bytes_ = 0;
  std::uint64_t next_ticket_ = 1;
  std::uint64_t committed_through_ = 0;
  bool stopping_ = false;
  bool stopped_ = false;  // the thread has ended: Append commits on its caller's thread
  EventWriterStats stats_;
  std::thread thread_;
};

}  // namespace wheelwear::storage
