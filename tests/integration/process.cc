#include "tests/integration/process.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

namespace wheelwear::testing {
namespace {

std::vector<char*> CArgs(const std::vector<std::string>& argv) {
  std::vector<char*> out;
  for (const auto& a : argv) out.push_back(const_cast<char*>(a.c_str()));
  out.push_back(nullptr);
  return out;
}

using base::WaitFor;

}  // namespace

TempDir::TempDir() {
  std::string tmpl = (std::filesystem::temp_directory_path() / "wheelwear-test-XXXXXX").string();
  path_ = mkdtemp(tmpl.data());
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

DaemonProcess::DaemonProcess(const std::filesystem::path& binary,
                             const std::filesystem::path& data_dir,
                             const std::vector<std::string>& extra_args) {
  const auto port_file = data_dir / "port";
  log_path_ = (data_dir / "wheelweard.log").string();
  std::filesystem::create_directories(data_dir);
  std::filesystem::remove(port_file);
  std::vector<std::string> argv = {binary.string(),   "--listen",        "127.0.0.1:0",
                                   "--data-dir",      data_dir.string(), "--port-file",
                                   port_file.string()};
  argv.insert(argv.end(), extra_args.begin(), extra_args.end());
  pid_ = fork();
  if (pid_ == 0) {
    int log = open(log_path_.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    dup2(log, STDOUT_FILENO);
    dup2(log, STDERR_FILENO);
    auto args = CArgs(argv);
    execv(args[0], args.data());
    _exit(127);
  }
  // The daemon writes its port once it listens; give it up to 20 s (sanitizer builds are slow).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream in(port_file);
    int port = 0;
    if (in >> port && port > 0) {
      port_ = port;
      return;
    }
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

DaemonProcess::~DaemonProcess() {
  if (pid_ > 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
}

int DaemonProcess::Stop(int signal, std::chrono::milliseconds timeout) {
  if (pid_ <= 0) return -1;
  kill(pid_, signal);
  const int code = WaitFor(pid_, timeout);
  pid_ = -1;
  return code;
}

std::string Slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

CommandResult SvgOutline(const std::filesystem::path& svg) {
  return RunCommand({"/usr/bin/python3", "-c",
                     "import sys, xml.etree.ElementTree as E\n"
                     "root = E.parse(sys.argv[1]).getroot()\n"
                     "ns = '{http://www.w3.org/2000/svg}'\n"
                     "names = [p.get('data-name') or '' for p in root.iter(ns + 'polyline')]\n"
                     "print(len(list(root.iter(ns + 'rect'))), ';'.join(names))\n"
                     "print(';'.join(t.text or '' for t in root.iter(ns + 'text')))\n",
                     svg.string()});
}

bool MakeTestPki(const std::filesystem::path& dir, std::string* error) {
  const auto p = [&](const char* name) { return (dir / name).string(); };
  std::ofstream(dir / "server.ext") << "subjectAltName=IP:127.0.0.1,DNS:localhost\n";
  std::ofstream(dir / "client.ext") << "extendedKeyUsage=clientAuth\n";
  const std::vector<std::vector<std::string>> steps = {
      {"openssl", "req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1",
       "-nodes", "-keyout", p("ca.key"), "-out", p("ca.pem"), "-days", "2", "-subj",
       "/CN=wheelwear test CA"},
      {"openssl", "req", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes",
       "-keyout", p("server.key"), "-out", p("server.csr"), "-subj", "/CN=localhost"},
      {"openssl", "x509", "-req", "-in", p("server.csr"), "-CA", p("ca.pem"), "-CAkey", p("ca.key"),
       "-CAcreateserial", "-out", p("server.pem"), "-days", "2", "-extfile", p("server.ext")},
      {"openssl", "req", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes",
       "-keyout", p("client.key"), "-out", p("client.csr"), "-subj", "/CN=wheelwear test client"},
      {"openssl", "x509", "-req", "-in", p("client.csr"), "-CA", p("ca.pem"), "-CAkey", p("ca.key"),
       "-CAcreateserial", "-out", p("client.pem"), "-days", "2", "-extfile", p("client.ext")},
  };
  for (const auto& step : steps) {
    const CommandResult r = RunCommand(step, std::chrono::seconds(30));
    if (r.exit_code != 0) {
      *error = "openssl " + step[1] + " failed: " + r.err;
      return false;
    }
  }
  return true;
}

}  // namespace wheelwear::testing
