// `wheelweard worker`: runs one job for an executor other than the local pool (a Slurm array
// task). It fetches the job from the daemon, runs the same simulation as a local worker
// (api/engine.h) and reports the events back in batches, retrying while the daemon is
// unreachable (a restart), so the daemon stays the only writer of its database.
#pragma once

#include <chrono>
#include <string>

namespace wheelwear::server {

struct WorkerOptions {
  std::string server_address;  // host:port of the daemon
  std::string job_id;
  std::string token;   // the job's worker token (WHEELWEAR_WORKER_TOKEN)
  std::string tls_ca;  // a CA file: talk TLS to the daemon, trusting it
  // How long to keep retrying a call while the daemon does not answer.
  std::chrono::seconds retry_for{300};
  // Wall-clock time between checkpoints sent to the daemon (0: at every progress report); the
  // next attempt of a job whose worker died goes on from the last one.
  std::chrono::milliseconds checkpoint_interval{10000};
};

// 0: the job ran to its end (or was not to be run); 1: the simulation could not start;
// 2: an unusable setting (the CA file); 3: the daemon refused the worker or stayed unreachable.
// Errors are logged as one line.
int RunWorker(const WorkerOptions& options);

}  // namespace wheelwear::server
