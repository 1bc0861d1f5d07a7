// Settings of the daemon, from its command line (server/main.cc).
#pragma once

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
  SlurmOptions slurm;               // for executor "slurm"
};

}  // namespace wheelwear::server
