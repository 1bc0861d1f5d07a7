// Settings of the daemon, from its command line (server/main.cc).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "server/slurm.h"

namespace wheelwear::server {

struct DaemonConfig {
  // host:port; port 0 picks a free one (written to port_file when set).
  std::string listen_address;
  std::filesystem::path data_dir = "var";
  std::filesystem::path port_file;  // empty: none
  int workers = 0;                  // jobs run at once; 0: one per core
  std::string executor = "local";   // "local" or "slurm"
  // Limits, each settable (docs/operations.md).
  size_t max_queue = 1000;
  size_t max_sweep_jobs = 1000;
  size_t max_profile_points = 20000;
  double max_simulated_time_s = 3600;
  size_t max_message_bytes = 16 << 20;
  // The writer of running jobs' events: events queued at most (storage/event_writer.h).
  size_t writer_max_queued_events = 1024;
  // Seconds the events of running jobs wait for space on a full disk before their jobs fail.
  double storage_full_timeout_s = 600;
  // The database file at most, in bytes (0: as the disk allows); beyond, as on a full disk.
  std::uint64_t max_database_bytes = 0;
  // What one job may store (events and snapshots), in bytes (0: no quota); beyond, it fails.
  std::uint64_t max_job_bytes = 0;
  // Wall-clock seconds between checkpoints of a running job's engine (0: every progress report).
  double checkpoint_interval_s = 10;
  // TLS: the server's certificate chain and key (PEM files); with a client CA, clients must
  // present a certificate it signed. Empty: plaintext.
  std::filesystem::path tls_cert;
  std::filesystem::path tls_key;
  std::filesystem::path tls_client_ca;
  // Bearer tokens, one per line: every API call must carry one. Empty: no tokens.
  std::filesystem::path auth_token_file;
  // Serve beyond loopback with neither tokens nor TLS (refused otherwise).
  bool allow_insecure = false;
  SlurmOptions slurm;          // for executor "slurm"
  int slurm_max_attempts = 1;  // runs of a job whose worker died, at most
};

}  // namespace wheelwear::server
