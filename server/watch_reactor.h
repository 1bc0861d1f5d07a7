// WatchJob on gRPC's callback API: a watcher is a reactor with no thread of its own. It writes
// one event at a time (one write in flight), takes the next ones from the job lifecycle (recent
// events from memory, older ones from storage), and when it has caught up subscribes to the
// EventHub, which wakes it on the publishing thread. A slow watcher holds back neither the run
// nor the other watchers: the run's events wait in the hub's ring or in storage.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>

#include <grpcpp/grpcpp.h>

#include "server/job_manager.h"

namespace wheelwear::server {

class WatchReactor final : public grpc::ServerWriteReactor<v1::JobEvent> {
 public:
  // Starts at once; deletes itself when the call is done. `refused` (a bad token, a missing id)
  // finishes it with that status before anything is read.
  WatchReactor(JobManager* jobs, const v1::WatchJobRequest& request, const grpc::Status& refused);

  void OnWriteDone(bool ok) override;
  void OnCancel() override;
  void OnDone() override;

 private:
  // What the reactor and a hub notification share; outlives the reactor when a notification is
  // still on its way.
  struct Shared {
    std::mutex mu;
    WatchReactor* reactor = nullptr;  // null once the call is done
  };
  // Writes the next event, finishes, or subscribes for more. Called with no write in flight.
  void Next();

  JobManager* const jobs_;
  EventHub* const hub_;
  const std::string job_id_;
  const bool light_;
  std::shared_ptr<Shared> shared_;
  // Guarded by shared_->mu.
  std::uint64_t after_;
  std::deque<JobManager::EventPtr> pending_;
  JobManager::EventPtr current_;  // the event being written
  bool writing_ = false;
  bool reading_ = false;
  bool finished_ = false;
  bool cancelled_ = false;
  std::uint64_t subscription_ = 0;
  grpc::Status end_;
};

}  // namespace wheelwear::server
