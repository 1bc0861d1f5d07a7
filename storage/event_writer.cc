#include "storage/event_writer.h"

namespace wheelwear::storage {

EventWriter::EventWriter(Commit commit, EventWriterOptions options)
    : commit_(std::move(commit)), options_(options), thread_([this] { Run(); }) {}

EventWriter::~EventWriter() { Stop(); }

std::uint64_t EventWriter::Append(std::string job_id, v1::JobEvent event) {
  const size_t bytes = event.ByteSizeLong();
  return Add({std::move(job_id), std::move(event), nullptr, 0, bytes});
}

std::uint64_t EventWriter::Append(std::string job_id,
                                  std::shared_ptr<const v1::EngineCheckpoint> checkpoint) {
  const size_t bytes = checkpoint->ByteSizeLong();
  return Add({std::move(job_id), {}, std::move(checkpoint), 0, bytes});
}

std::uint64_t EventWriter::Add(Item item) {
  const size_t bytes = item.bytes;
  std::unique_lock lock(mu_);
  ++stats_.appended;
  if (stopped_) {
    const std::uint64_t ticket = item.ticket = next_ticket_++;
    std::vector<Item> batch;
    batch.push_back(std::move(item));
    lock.unlock();
    commit_(&batch);
    lock.lock();
    stats_.committed += batch.size();
    stats_.dropped += 1 - batch.size();
    return ticket;
  }
  // An item bigger than the whole bound goes alone rather than never.
  auto room = [&] {
    return queue_.empty() ||
           (queue_.size() < options_.max_events && queued_bytes_ + bytes <= options_.max_bytes);
  };
  if (!room() && item.event.has_progress()) {
    for (auto it = queue_.rbegin(); it != queue_.rend(); ++it) {
      if (it->job_id != item.job_id) continue;
      if (!it->event.has_progress()) break;  // a snapshot or more follows: keep the order
      queued_bytes_ = queued_bytes_ - it->bytes + bytes;
      it->event = std::move(item.event);
      it->bytes = bytes;
      ++stats_.coalesced;
      return it->ticket;
    }
  }
  if (!room()) {
    const auto start = std::chrono::steady_clock::now();
    room_cv_.wait(lock, room);
    stats_.waited_s +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  item.ticket = next_ticket_++;
  const std::uint64_t ticket = item.ticket;
  queue_.push_back(std::move(item));
  queued_bytes_ += bytes;
  stats_.max_queued = std::max(stats_.max_queued, queue_.size());
  work_cv_.notify_one();
  return ticket;
}

void EventWriter::WaitCommitted(std::uint64_t ticket) {
  std::unique_lock lock(mu_);
  room_cv_.wait(lock, [&] { return committed_through_ >= ticket || stopped_; });
}

void EventWriter::Run() {
  std::unique_lock lock(mu_);
  while (true) {
    work_cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) {  // stopping, and everything committed
      stopped_ = true;
      room_cv_.notify_all();
      return;
    }
    std::vector<Item> batch;
    while (!queue_.empty() && batch.size() < options_.max_batch_events) {
      queued_bytes_ -= queue_.front().bytes;
      batch.push_back(std::move(queue_.front()));
      queue_.pop_front();
    }
    room_cv_.notify_all();
    const std::uint64_t last_ticket = batch.back().ticket;
    const size_t taken = batch.size();
    lock.unlock();
    commit_(&batch);
    lock.lock();
    // Batches leave the queue from its front, so tickets are committed in order.
    committed_through_ = last_ticket;
    ++stats_.batches;
    stats_.committed += batch.size();  // what commit left in the batch: what it stored
    stats_.dropped += taken - batch.size();
    room_cv_.notify_all();
  }
}

void EventWriter::Stop() {
  {
    std::lock_guard lock(mu_);
    if (stopping_) return;
    stopping_ = true;
  }
  work_cv_.notify_all();
  thread_.join();
}

EventWriterStats EventWriter::stats() const {
  std::lock_guard lock(mu_);
  EventWriterStats s = stats_;
  s.queued = queue_.size();
  return s;
}

}  // namespace wheelwear::storage
