#include "server/local_executor.h"

#include <memory>

namespace wheelwear::server {

void LocalExecutor::Start(const std::string& /*daemon_address*/) {
  if (!threads_.empty()) return;
  for (int i = 0; i < count_; ++i) threads_.emplace_back([this] { Work(); });
}

void LocalExecutor::Stop() {
  for (auto& t : threads_) t.join();
  threads_.clear();
}

void LocalExecutor::Work() {
  while (const std::optional<std::string> id = host_->NextQueued()) Run(*id);
}

void LocalExecutor::Run(const std::string& id) {
  std::optional<LocalRun> run = host_->BeginLocalRun(id);
  if (!run) return;
  api::JobCheckpoints checkpoints;
  if (run->resume) {
    checkpoints.resume = &*run->resume;
    checkpoints.resume_run_index = run->resume_run_index;
  }
  // Stopped by the daemon's shutdown: the run checkpoints at its next progress report and
  // stops there.
  checkpoints.due = api::CheckpointEvery(host_->checkpoint_interval(), &run->shutting_down);
  checkpoints.save = [&](v1::EngineCheckpoint cp) { host_->SaveCheckpoint(id, std::move(cp)); };
  auto sink = [&](v1::JobEvent e) {
    if (!host_->MayGoOn(id, &*run)) return false;
    if (e.run_index() > run->stored) host_->Append(id, std::move(e));  // else stored before
    return !run->shutting_down;
  };
  const api::JobRunOutcome outcome = api::RunJob(run->c, sink, checkpoints);
  host_->EndLocalRun(id, outcome);
}

}  // namespace wheelwear::server
