// The local executor: `workers` threads of the daemon, each taking the next queued job and
// running it to its end (api/engine.h), its events handed to the lifecycle as they come.
#pragma once

#include <thread>
#include <vector>

#include "server/executor.h"

namespace wheelwear::server {

class LocalExecutor final : public Executor {
 public:
  LocalExecutor(JobHost* host, int workers) : host_(host), count_(workers > 0 ? workers : 1) {}
  ~LocalExecutor() override { Stop(); }
  LocalExecutor(const LocalExecutor&) = delete;
  LocalExecutor& operator=(const LocalExecutor&) = delete;

  ExecutorKind kind() const override { return ExecutorKind::kLocal; }
  void Start(const std::string& daemon_address) override;
  void Stop() override;
  std::uint32_t workers() const override { return static_cast<std::uint32_t>(count_); }

 private:
  void Work();
  void Run(const std::string& id);

  JobHost* const host_;
  const int count_;
  std::vector<std::thread> threads_;  // started and joined by the daemon's own thread
};

}  // namespace wheelwear::server
