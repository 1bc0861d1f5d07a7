#include "server/worker.h"

#include <optional>
#include <thread>

#include <grpcpp/grpcpp.h>
#include <spdlog/spdlog.h>

#include "api/engine.h"
#include "api/jobspec.h"
#include "server/auth.h"
#include "wheelwear/v1/service.grpc.pb.h"

namespace wheelwear::server {
namespace {

// A daemon that is restarting refuses calls (UNAVAILABLE) or cancels those in flight (CANCELLED;
// the worker never cancels its own). A batch that was taken in before the answer was lost is
// recognised by its worker sequence numbers when sent again.
bool Transient(const grpc::Status& s) {
  return s.error_code() == grpc::StatusCode::UNAVAILABLE ||
         s.error_code() == grpc::StatusCode::CANCELLED ||
         s.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED;
}

// A checkpoint travels with at most 1 MB of events: 3 MB in all, under gRPC's default limit.
constexpr size_t kMaxCheckpointBytes = 2 << 20;

class Reporter {
 public:
  explicit Reporter(const WorkerOptions& o) : options_(o) {
    grpc::ChannelArguments args;
    // Reconnect quickly once a restarted daemon listens again.
    args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, 1000);
    args.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, 200);
    args.SetMaxReceiveMessageSize(64 << 20);
    std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
    if (!o.tls_ca.empty()) {
      grpc::SslCredentialsOptions tls;
      if (!ReadPemFile("--tls-ca", o.tls_ca, &tls.pem_root_certs, &error_)) return;
      credentials = grpc::SslCredentials(tls);
    }
    stub_ = v1::Wheelwear::NewStub(grpc::CreateCustomChannel(o.server_address, credentials, args));
  }

  // Calls `rpc` until it answers or fails for good, retrying transient failures.
  template <typename Call>
  grpc::Status Retry(const Call& rpc) {
    const auto give_up = std::chrono::steady_clock::now() + options_.retry_for;
    auto pause = std::chrono::milliseconds(200);
    while (true) {
      grpc::ClientContext context;
      context.AddMetadata("authorization", "Bearer " + options_.token);
      context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
      context.set_wait_for_ready(true);
      grpc::Status s = rpc(&context);
      if (s.ok() || !Transient(s) || std::chrono::steady_clock::now() > give_up) return s;
      std::this_thread::sleep_for(pause);
      pause = std::min(pause * 2, std::chrono::milliseconds(2000));
    }
  }

  grpc::Status Start(v1::StartWorkResponse* response) {
    v1::StartWorkRequest request;
    request.set_job_id(options_.job_id);
    return Retry([&](grpc::ClientContext* c) { return stub_->StartWork(c, request, response); });
  }

  // Sends the pending events, and the checkpoint when one is set; false when the daemon says
  // stop (or cannot be reached).
  bool Flush() {
    if (pending_.empty() && !checkpoint_) return !cancel_;
    v1::ReportWorkRequest request;
    request.set_job_id(options_.job_id);
    request.set_first_worker_seq(next_seq_);
    for (auto& e : pending_) *request.add_events() = std::move(e);
    if (checkpoint_) *request.mutable_checkpoint() = std::move(*checkpoint_);
    v1::ReportWorkResponse response;
    const grpc::Status s =
        Retry([&](grpc::ClientContext* c) { return stub_->ReportWork(c, request, &response); });
    if (!s.ok()) {
      error_ = "reporting to " + options_.server_address + ": " + s.error_message();
      cancel_ = true;
      return false;
    }
    next_seq_ += pending_.size();
    pending_.clear();
    pending_bytes_ = 0;
    checkpoint_.reset();
    if (response.cancel()) cancel_ = true;
    return !cancel_;
  }

  // Goes with the next Flush, behind the events added before it.
  void SetCheckpoint(v1::EngineCheckpoint cp) { checkpoint_ = std::move(cp); }
  void Add(v1::JobEvent e) {
    pending_bytes_ += e.ByteSizeLong();
    pending_.push_back(std::move(e));
  }
  // Batches stay well under the daemon's message size limit (4 MB by default).
  bool Full() const { return pending_bytes_ > (1u << 20); }
  const std::string& error() const { return error_; }

 private:
  WorkerOptions options_;
  std::unique_ptr<v1::Wheelwear::Stub> stub_;
  std::vector<v1::JobEvent> pending_;
  std::optional<v1::EngineCheckpoint> checkpoint_;
  size_t pending_bytes_ = 0;
  std::uint64_t next_seq_ = 1;
  bool cancel_ = false;
  std::string error_;
};

}  // namespace

int RunWorker(const WorkerOptions& options) {
  Reporter reporter(options);
  if (!reporter.error().empty()) {  // its settings (the CA file) were unusable
    spdlog::error("job {}: {}", options.job_id, reporter.error());
    return 2;
  }
  v1::StartWorkResponse start;
  if (grpc::Status s = reporter.Start(&start); !s.ok()) {
    spdlog::error("job {}: the daemon at {} refused the worker: {}", options.job_id,
                  options.server_address, s.error_message());
    return 3;
  }
  if (!start.run()) {
    spdlog::info("job {}: not run: {}", options.job_id, start.reason());
    return 0;
  }
  simulation::Case c;
  if (auto error = api::ToCase(start.job().spec(), api::BuiltinProfiles(), &c)) {
    v1::JobEvent e;
    e.mutable_state()->set_state(v1::JOB_STATE_FAILED);
    e.mutable_state()->set_reason("spec." + *error);
    reporter.Add(e);
    reporter.Flush();
    spdlog::error("job {}: spec.{}", options.job_id, *error);
    return 1;
  }
  spdlog::info("job {}: running", options.job_id);
  // Progress comes every 0.5 s of simulated time: each one sends what came before it, snapshots
  // included, in one batch (sooner when the batch grows large).
  // A run again after an earlier worker died: its first events are stored already, and it goes
  // on from the last checkpoint that worker reported when there is one for this case.
  const std::uint64_t stored = start.skip_events();
  api::JobCheckpoints checkpoints;
  api::EngineState resume;
  if (start.has_checkpoint() && api::CheckpointFromProto(start.checkpoint(), c, &resume)) {
    checkpoints.resume = &resume;
    checkpoints.resume_run_index = start.checkpoint().run_index();
    spdlog::info("job {}: going on from its checkpoint at {}", options.job_id,
                 api::CheckpointPlace(start.checkpoint()));
  } else if (stored > 0) {
    spdlog::info("job {}: replaying {} stored events", options.job_id, stored);
  }
  checkpoints.due = api::CheckpointEvery(options.checkpoint_interval);
  checkpoints.save = [&](v1::EngineCheckpoint cp) {
    // With the events of a batch it must fit the daemon's message size; a larger one (a long
    // run's time history) is left out, and a next attempt replays instead.
    if (cp.ByteSizeLong() > kMaxCheckpointBytes) return;
    reporter.SetCheckpoint(std::move(cp));
    reporter.Flush();
  };
  const api::JobRunOutcome outcome = api::RunJob(
      c,
      [&](v1::JobEvent e) {
        if (e.run_index() <= stored) return true;
        const bool progress = e.has_progress();
        reporter.Add(std::move(e));
        return progress || reporter.Full() ? reporter.Flush() : true;
      },
      checkpoints);
  if (!reporter.error().empty()) {
    spdlog::error("job {}: {}", options.job_id, reporter.error());
    return 3;
  }
  if (outcome.cancelled) {
    spdlog::info("job {}: cancelled", options.job_id);
    return 0;
  }
  for (const auto& e : outcome.final_events) reporter.Add(e);
  reporter.Flush();
  if (!reporter.error().empty()) {
    spdlog::error("job {}: {}", options.job_id, reporter.error());
    return 3;
  }
  spdlog::info("job {}: {}", options.job_id,
               api::FinalState(outcome) == v1::JOB_STATE_SUCCEEDED ? "succeeded" : "stopped");
  return 0;
}

}  // namespace wheelwear::server
