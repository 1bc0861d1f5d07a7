#include "server/event_hub.h"

#include <algorithm>

#include "server/job_state.h"

namespace wheelwear::server {
namespace {

bool EndsItsJob(const v1::JobEvent& e) { return e.has_state() && IsTerminal(e.state().state()); }

}  // namespace

EventHub::EventHub(Limits limits) : limits_(limits) {}

EventHub::EventPtr EventHub::Light(const EventPtr& whole) {
  if (!whole->has_snapshot() && !whole->has_wear_depth()) return whole;
  auto light = std::make_shared<v1::JobEvent>(*whole);
  if (light->has_snapshot()) {
    light->mutable_snapshot()->clear_y_m();
    light->mutable_snapshot()->clear_z_m();
  } else {
    light->mutable_wear_depth()->clear_y_m();
    light->mutable_wear_depth()->clear_laws();
  }
  return light;
}

void EventHub::Stage(const std::string& job_id, v1::JobEvent event) {
  base::MutexLock lock(&mu_);
  staged_.emplace_back(job_id, std::move(event));
}

std::vector<std::pair<std::string, EventHub::EventPtr>> EventHub::Publish(bool committed) {
  std::vector<std::pair<std::string, EventPtr>> published;
  std::vector<std::function<void()>> due;
  {
    base::MutexLock lock(&mu_);
    if (staged_.empty()) return published;
    published.reserve(staged_.size());
    std::vector<std::string> jobs;
    for (auto& [id, e] : staged_) {
      auto event = std::make_shared<const v1::JobEvent>(std::move(e));
      if (committed) {
        Remember(id, event);
        jobs.push_back(id);
      } else {
        recent_.erase(id);
      }
      published.emplace_back(std::move(id), std::move(event));
    }
    staged_.clear();
    if (committed) {
      published_.NotifyAll();
      due = Due(jobs);
    }
  }
  for (auto& notify : due) notify();
  return published;
}

void EventHub::Add(const std::string& job_id, v1::JobEvent event) {
  std::vector<std::function<void()>> due;
  {
    base::MutexLock lock(&mu_);
    Remember(job_id, std::make_shared<const v1::JobEvent>(std::move(event)));
    published_.NotifyAll();
    due = Due({job_id});
  }
  for (auto& notify : due) notify();
}

std::vector<std::function<void()>> EventHub::Due(const std::vector<std::string>& job_ids) {
  std::vector<std::function<void()>> due;
  if (subscriptions_.empty()) return due;
  for (auto it = subscriptions_.begin(); it != subscriptions_.end();) {
    const auto latest = latest_.find(it->second.job_id);
    const bool answered =
        std::find(job_ids.begin(), job_ids.end(), it->second.job_id) != job_ids.end() &&
        latest != latest_.end() && latest->second > it->second.after_seq;
    if (answered) {
      due.push_back(std::move(it->second.notify));
      it = subscriptions_.erase(it);
    } else {
      ++it;
    }
  }
  return due;
}

std::uint64_t EventHub::Subscribe(const std::string& job_id, std::uint64_t after_seq,
                                  std::function<void()> notify) {
  base::MutexLock lock(&mu_);
  if (closed_) return 0;
  const auto latest = latest_.find(job_id);
  if (latest != latest_.end() && latest->second > after_seq) return 0;
  const std::uint64_t id = next_subscription_++;
  subscriptions_.emplace(id, Subscription{job_id, after_seq, std::move(notify)});
  return id;
}

void EventHub::Unsubscribe(std::uint64_t id) {
  base::MutexLock lock(&mu_);
  subscriptions_.erase(id);
}

bool EventHub::closed() {
  base::MutexLock lock(&mu_);
  return closed_;
}

size_t EventHub::subscriptions() {
  base::MutexLock lock(&mu_);
  return subscriptions_.size();
}

void EventHub::Remember(const std::string& job_id, EventPtr event) {
  std::uint64_t& latest = latest_[job_id];
  latest = std::max(latest, event->seq());
  if (EndsItsJob(*event)) {
    recent_.erase(job_id);  // an ended job's events are read from storage
    return;
  }
  RecentEvents& r = recent_[job_id];
  r.bytes += event->ByteSizeLong();
  r.events.emplace_back(std::move(event), nullptr);
  while (r.events.size() > limits_.events_per_job ||
         (r.bytes > limits_.bytes_per_job && r.events.size() > 1)) {
    r.bytes -= r.events.front().first->ByteSizeLong();
    r.events.pop_front();
  }
}

bool EventHub::Recent(const std::string& job_id, std::uint64_t after_seq, bool light, size_t max,
                      std::vector<EventPtr>* out) {
  base::MutexLock lock(&mu_);
  const auto r = recent_.find(job_id);
  if (r == recent_.end() || r->second.events.empty() ||
      r->second.events.front().first->seq() > after_seq + 1) {
    return false;  // nothing in memory, or not reaching back far enough
  }
  for (auto& [whole, thin] : r->second.events) {
    if (whole->seq() <= after_seq || out->size() >= max) continue;
    if (light && thin == nullptr) thin = Light(whole);  // once, for every light watcher
    out->push_back(light ? thin : whole);
  }
  return true;
}

bool EventHub::WaitNewer(const std::string& job_id, std::uint64_t after_seq,
                         std::chrono::steady_clock::time_point deadline) {
  base::MutexLock lock(&mu_);
  while (true) {
    const auto latest = latest_.find(job_id);
    if (latest != latest_.end() && latest->second > after_seq) return true;
    if (closed_ || !published_.WaitUntil(&lock, deadline)) return false;
  }
}

std::uint64_t EventHub::LatestSeq(const std::string& job_id) {
  base::MutexLock lock(&mu_);
  const auto latest = latest_.find(job_id);
  return latest != latest_.end() ? latest->second : 0;
}

void EventHub::Forget(const std::string& job_id) {
  base::MutexLock lock(&mu_);
  recent_.erase(job_id);
  latest_.erase(job_id);
}

void EventHub::Close() {
  std::vector<std::function<void()>> due;
  {
    base::MutexLock lock(&mu_);
    closed_ = true;
    published_.NotifyAll();
    for (auto& [id, sub] : subscriptions_) due.push_back(std::move(sub.notify));
    subscriptions_.clear();
  }
  for (auto& notify : due) notify();
}

size_t EventHub::jobs_held() {
  base::MutexLock lock(&mu_);
  return recent_.size();
}

}  // namespace wheelwear::server
