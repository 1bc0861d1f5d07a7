// Test helpers that run the real binaries: a daemon in the background on a free loopback port,
// and one-shot commands with their output captured.
#pragma once

#include <signal.h>
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/subprocess.h"

namespace wheelwear::testing {

// Runs argv[0] with the arguments, waits at most the timeout, captures stdout and stderr.
using base::CommandResult;
using base::RunCommand;

// The whole file ("" when it cannot be read).
std::string Slurp(const std::filesystem::path& file);

// Parses an SVG file as XML (python3's ElementTree) and prints, on the first line, the number of
// rect elements and the data-name of every polyline joined by ';', and on the second the text of
// every text element joined by ';'. Exit code non-zero when the file is not well-formed XML.
CommandResult SvgOutline(const std::filesystem::path& svg);

// A test CA and certificates signed by it, made with the openssl command in `dir`: ca.pem,
// server.pem/server.key (for 127.0.0.1 and localhost), client.pem/client.key. False with the
// reason in `error` when openssl fails.
bool MakeTestPki(const std::filesystem::path& dir, std::string* error);

#ifdef WHEELWEAR_SOURCE_DIR
// examples/quickstart.json with its simulated time replaced: the short case most tests run.
inline nlohmann::json QuickstartCase(double simulated_time_s) {
  nlohmann::json c =
      nlohmann::json::parse(Slurp(std::string(WHEELWEAR_SOURCE_DIR) + "/examples/quickstart.json"));
  c["simulated_time_s"] = simulated_time_s;
  return c;
}

// examples/life/aar-1in20-tangent.json made short: 1 s runs to 20,000 km, limited by a 0.02 mm
// hollow that every wheel reaches within a few steps.
inline nlohmann::json ShortLifeCase() {
  nlohmann::json c = nlohmann::json::parse(
      Slurp(std::string(WHEELWEAR_SOURCE_DIR) + "/examples/life/aar-1in20-tangent.json"));
  c["simulated_time_s"] = 1.0;
  c["life"]["target_distance_km"] = 20000;
  c["life"]["limits"] = {{"hollow_max_m", 2e-5}};
  return c;
}
#endif

// A fresh temporary folder, removed with everything in it at destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// The real wheelweard, started on 127.0.0.1 with a free port and the given data dir.
class DaemonProcess {
 public:
  DaemonProcess(const std::filesystem::path& binary, const std::filesystem::path& data_dir,
                const std::vector<std::string>& extra_args = {});
  ~DaemonProcess();  // SIGKILL if still running
  DaemonProcess(const DaemonProcess&) = delete;
  DaemonProcess& operator=(const DaemonProcess&) = delete;

  bool started() const { return port_ > 0; }
  int port() const { return port_; }
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  pid_t pid() const { return pid_; }
  const std::string& log_path() const { return log_path_; }
  // Sends `signal` and waits up to `timeout` for the exit; returns the exit code, 128 + N on
  // death by signal N (a crash at shutdown: 134 SIGABRT, 139 SIGSEGV), -1 on a timeout.
  int Stop(int signal = SIGTERM, std::chrono::milliseconds timeout = std::chrono::seconds(10));

 private:
  pid_t pid_ = -1;
  int port_ = 0;
  std::string log_path_;
};

}  // namespace wheelwear::testing
