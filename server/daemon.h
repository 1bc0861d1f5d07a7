// The daemon's life: open the database, serve the API with health and reflection, shut down
// cleanly.
#pragma once

#include <memory>
#include <string>

#include "server/config.h"

namespace grpc {
class Server;
class HealthCheckServiceInterface;
}  // namespace grpc

namespace wheelwear::storage {
class Database;
}
namespace wheelwear::base {
class FileLock;
}

namespace wheelwear::server {

class WheelwearService;
class JobManager;

class Daemon {
 public:
  Daemon();
  ~Daemon();
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  // The lock file in the data dir that keeps a second daemon from using it.
  static constexpr const char* kLockFileName = "wheelweard.lock";

  // Takes the data dir's lock, opens the database and starts serving. On failure returns false with
  // one readable line.
  bool Start(const DaemonConfig& config, std::string* error);
  int port() const { return port_; }
  // Marks health NOT_SERVING, stops accepting calls and waits for running ones (up to the
  // deadline), then closes the database.
  void Shutdown();

 private:
  // The data dir's lock, then the database and its reader connection.
  bool OpenStorage(const DaemonConfig& config, std::string* error);

  std::unique_ptr<base::FileLock> data_dir_lock_;
  std::unique_ptr<storage::Database> database_;
  std::unique_ptr<storage::Database> reader_;  // for the read-only calls
  std::unique_ptr<JobManager> jobs_;
  std::unique_ptr<WheelwearService> service_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
};

}  // namespace wheelwear::server
