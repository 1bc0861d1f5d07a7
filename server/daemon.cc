#include "server/daemon.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <thread>

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>
#include <spdlog/spdlog.h>

#include "base/file_lock.h"
#include "server/auth.h"
#include "server/job_manager.h"
#include "server/service.h"
#include "storage/database.h"

namespace wheelwear::server {

namespace {

// The options of the job lifecycle and its executor, from the daemon's.
JobManagerOptions JobOptions(const DaemonConfig& config) {
  JobManagerOptions job_options;
  job_options.workers = config.workers > 0
                            ? config.workers
                            : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  job_options.executor = ExecutorKindFromName(config.executor).value_or(ExecutorKind::kLocal);
  job_options.max_queue = config.max_queue;
  job_options.max_sweep_jobs = config.max_sweep_jobs;
  job_options.max_profile_points = config.max_profile_points;
  job_options.max_simulated_time_s = config.max_simulated_time_s;
  job_options.max_message_bytes = config.max_message_bytes;
  job_options.writer.max_events = config.writer_max_queued_events;
  job_options.checkpoint_interval =
      std::chrono::milliseconds(std::llround(config.checkpoint_interval_s * 1000));
  job_options.storage_full_timeout =
      std::chrono::milliseconds(std::llround(config.storage_full_timeout_s * 1000));
  job_options.max_job_bytes = config.max_job_bytes;
  job_options.max_database_bytes = config.max_database_bytes;
  job_options.slurm = config.slurm;
  job_options.slurm_max_attempts = config.slurm_max_attempts;
  if (job_options.slurm.work_dir.empty()) job_options.slurm.work_dir = config.data_dir / "slurm";
  if (job_options.slurm.worker_binary.empty()) {
    std::error_code ec;
    job_options.slurm.worker_binary = std::filesystem::read_symlink("/proc/self/exe", ec);
  }
  job_options.slurm.work_dir = std::filesystem::absolute(job_options.slurm.work_dir);
  if (job_options.slurm.worker_tls_ca.empty()) job_options.slurm.worker_tls_ca = config.tls_cert;
  return job_options;
}

// Tokens and credentials, before anything listens: a setting that cannot be read stops the
// start, and so does an open API beyond loopback.
bool Security(const DaemonConfig& config, std::vector<std::string>* tokens_out,
              std::shared_ptr<grpc::ServerCredentials>* credentials_out, std::string* error) {
  std::vector<std::string> tokens;
  if (!config.auth_token_file.empty() &&
      !LoadTokenFile(config.auth_token_file.string(), &tokens, error)) {
    return false;
  }
  const bool use_tls = !config.tls_cert.empty() || !config.tls_key.empty();
  const bool loopback = IsLoopbackListenAddress(config.listen_address);
  if (!loopback && tokens.empty() && !use_tls && !config.allow_insecure) {
    *error = "--listen " + config.listen_address +
             ": beyond loopback the whole API would be open to anyone who reaches it; protect it "
             "with --auth-token-file and --tls-cert/--tls-key, or give --allow-insecure";
    return false;
  }
  if (!config.auth_token_file.empty() && ReadableByOthers(config.auth_token_file)) {
    spdlog::warn("--auth-token-file {}: readable by other users (chmod 600 it)",
                 config.auth_token_file.string());
  }
  if (!loopback && !use_tls) {
    spdlog::warn(
        "--listen {}: plaintext beyond loopback{}", config.listen_address,
        tokens.empty() ? " and no tokens (--allow-insecure)" : ": tokens can be read on the wire");
  }
  std::shared_ptr<grpc::ServerCredentials> credentials = grpc::InsecureServerCredentials();
  if (use_tls) {
    std::string cert, key, client_ca;
    if (!ReadPemFile("--tls-cert", config.tls_cert, &cert, error) ||
        !ReadPemFile("--tls-key", config.tls_key, &key, error)) {
      return false;
    }
    grpc::SslServerCredentialsOptions tls(GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE);
    tls.pem_key_cert_pairs.push_back({key, cert});
    if (!config.tls_client_ca.empty()) {
      if (!ReadPemFile("--tls-client-ca", config.tls_client_ca, &client_ca, error)) return false;
      tls.pem_root_certs = client_ca;
      tls.client_certificate_request = GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY;
    }
    credentials = grpc::SslServerCredentials(tls);
  } else if (!config.tls_client_ca.empty()) {
    *error = "--tls-client-ca: needs --tls-cert and --tls-key";
    return false;
  }
  *tokens_out = std::move(tokens);
  *credentials_out = std::move(credentials);
  return true;
}

}  // namespace

Daemon::Daemon() = default;
Daemon::~Daemon() { Shutdown(); }

bool Daemon::OpenStorage(const DaemonConfig& config, std::string* error) {
  // One daemon per data dir: a second one would resume the jobs the first is running and write
  // their events twice. Taken before the database is opened, and held until the daemon ends.
  std::error_code mkdir_error;
  std::filesystem::create_directories(config.data_dir, mkdir_error);
  if (mkdir_error) {
    *error = "--data-dir: cannot create data directory " + config.data_dir.string() + ": " +
             mkdir_error.message();
    return false;
  }
  std::string lock_error;
  data_dir_lock_ = base::FileLock::TryAcquire(config.data_dir / kLockFileName, &lock_error);
  if (data_dir_lock_ == nullptr) {
    *error = "--data-dir " + config.data_dir.string() + ": in use by another wheelweard (" +
             lock_error + ")";
    return false;
  }
  const auto db_path = config.data_dir / storage::Database::kFileName;
  if (wheelwear::Status s = storage::Database::Open(db_path, &database_); !s.ok()) {
    *error = s.message();
    return false;
  }
  spdlog::info("database {} at schema version {}", db_path.string(), database_->schema_version());
  if (config.max_database_bytes > 0) {
    std::uint64_t in_force = 0;
    if (wheelwear::Status s = database_->SetMaxBytes(config.max_database_bytes, &in_force);
        !s.ok()) {
      *error = "--max-database-bytes: " + s.message();
      return false;
    }
    spdlog::info("database capped at {} bytes (--max-database-bytes {})", in_force,
                 config.max_database_bytes);
  }
  // A second connection for the read-only calls: in WAL mode they do not wait for commits.
  if (wheelwear::Status s = storage::Database::Open(db_path, &reader_); !s.ok()) {
    *error = s.message();
    return false;
  }
  return true;
}

bool Daemon::Start(const DaemonConfig& config, std::string* error) {
  if (!OpenStorage(config, error)) return false;
  const JobManagerOptions job_options = JobOptions(config);
  std::vector<std::string> tokens;
  std::shared_ptr<grpc::ServerCredentials> credentials;
  if (!Security(config, &tokens, &credentials, error)) return false;

  jobs_ = std::make_unique<JobManager>(database_.get(), job_options, reader_.get());
  service_ = std::make_unique<WheelwearService>(
      database_->schema_version(), std::chrono::system_clock::now(), jobs_.get(), tokens);
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();

  grpc::ServerBuilder builder;
  builder.AddListeningPort(config.listen_address, credentials, &port_);
  builder.RegisterService(service_.get());
  builder.SetMaxReceiveMessageSize(static_cast<int>(config.max_message_bytes));
  builder.SetMaxSendMessageSize(static_cast<int>(config.max_message_bytes));
  server_ = builder.BuildAndStart();
  if (server_ == nullptr || port_ == 0) {
    *error = "cannot listen on " + config.listen_address + " (address in use or invalid)";
    server_.reset();
    return false;
  }
  // The whole server (service "") and the API by its own name, as probes ask for either; the
  // storage callback below and the shutdown set both at once.
  server_->GetHealthCheckService()->SetServingStatus(wheelwear::v1::Wheelwear::service_full_name(),
                                                     true);
  server_->GetHealthCheckService()->SetServingStatus(true);
  spdlog::info("wheelweard listening on {} (port {}){}{}", config.listen_address, port_,
               config.tls_cert.empty() ? "" : ", TLS",
               tokens.empty() ? "" : ", bearer tokens required");
  // Workers on other machines reach the daemon at its listening host and actual port; a
  // wildcard host means loopback for workers on this machine (--slurm-worker-server otherwise).
  std::string host = config.listen_address.substr(0, config.listen_address.rfind(':'));
  if (host == "0.0.0.0" || host == "[::]" || host.empty()) host = "127.0.0.1";
  // Health follows the database's room: NOT_SERVING while nothing can be stored.
  grpc::HealthCheckServiceInterface* health = server_->GetHealthCheckService();
  jobs_->Start(host + ":" + std::to_string(port_),
               [health](bool writable) { health->SetServingStatus(writable); });

  if (!config.port_file.empty()) {
    // Written whole, then renamed, so a reader never sees half a number.
    const auto tmp = config.port_file.string() + ".tmp";
    std::ofstream(tmp) << port_ << "\n";
    std::filesystem::rename(tmp, config.port_file);
  }
  return true;
}

void Daemon::Shutdown() {
  if (server_ != nullptr) {
    spdlog::info("shutting down");
    server_->GetHealthCheckService()->SetServingStatus(false);
    // Running jobs stop at their next progress report and watchers are released first, so the
    // server's own shutdown does not wait on open streams.
    if (jobs_ != nullptr) jobs_->Shutdown();
    server_->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(3));
    server_->Wait();
    server_.reset();
  }
  service_.reset();
  jobs_.reset();
  reader_.reset();
  database_.reset();
  data_dir_lock_.reset();  // last: the database is closed
}

}  // namespace wheelwear::server
