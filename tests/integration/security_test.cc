// The daemon's optional security, with the real binaries on loopback: bearer tokens
// (--auth-token-file, the CLI's --token-file), TLS with a test CA made by openssl (--tls-cert,
// --tls-key, the CLI's --tls-ca) and client certificates (--tls-client-ca).
#include <algorithm>
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/integration/process.h"
#include "wheelwear/v1/service.grpc.pb.h"

namespace wheelwear::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
const std::string kQuickstart = std::string(WHEELWEAR_SOURCE_DIR) + "/examples/quickstart.json";

class SecurityTest : public ::testing::Test {
 protected:
  std::unique_ptr<DaemonProcess> Daemon(const std::vector<std::string>& args) {
    auto d = std::make_unique<DaemonProcess>(WHEELWEARD_BINARY, dir_.path() / "data", args);
    EXPECT_TRUE(d->started()) << "see " << d->log_path();
    return d;
  }
  static CommandResult Cli(const DaemonProcess& d, std::vector<std::string> args) {
    args.insert(args.begin(), {WHEELWEAR_BINARY, "--server", d.address(), "--timeout", "5"});
    return RunCommand(args, std::chrono::seconds(120));
  }
  std::string File(const std::string& name, const std::string& text) {
    const auto path = dir_.path() / name;
    std::ofstream(path) << text;
    return path.string();
  }
  std::string Pki(const char* name) {
    if (!pki_made_) {
      std::string error;
      pki_made_ = MakeTestPki(dir_.path(), &error);
      EXPECT_TRUE(pki_made_) << error;
    }
    return (dir_.path() / name).string();
  }
  TempDir dir_;
  bool pki_made_ = false;
};

// With --auth-token-file every API call needs one of its tokens; health stays open for probes.
TEST_F(SecurityTest, BearerTokensAreRequiredWhenConfigured) {
  auto d = Daemon({"--auth-token-file",
                   File("tokens", "# wheelwear API tokens\nfirst-token\n\n  second-token  \n")});
  const auto none = Cli(*d, {"jobs"});
  EXPECT_EQ(none.exit_code, 3);
  EXPECT_THAT(none.err, HasSubstr("wants a bearer token"));
  const auto wrong = Cli(*d, {"--token-file", File("wrong", "nope\n"), "jobs"});
  EXPECT_EQ(wrong.exit_code, 3);
  EXPECT_THAT(wrong.err, HasSubstr("not one this daemon accepts"));
  const auto right =
      Cli(*d, {"--token-file", File("right", "second-token\n"), "submit", kQuickstart, "--watch"});
  EXPECT_EQ(right.exit_code, 0) << right.err;
  EXPECT_THAT(right.out, HasSubstr("SUCCEEDED"));
  const auto health = Cli(*d, {"health"});
  EXPECT_EQ(health.exit_code, 0) << health.err;

  // The status code, as a gRPC client sees it.
  auto stub =
      v1::Wheelwear::NewStub(grpc::CreateChannel(d->address(), grpc::InsecureChannelCredentials()));
  grpc::ClientContext context;
  v1::ListJobsRequest request;
  v1::ListJobsResponse response;
  EXPECT_EQ(stub->ListJobs(&context, request, &response).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  // The workers' calls take their job's token, not an API token.
  grpc::ClientContext worker;
  worker.AddMetadata("authorization", "Bearer first-token");
  v1::StartWorkRequest start;
  start.set_job_id("j-000000000000");
  v1::StartWorkResponse started;
  EXPECT_EQ(stub->StartWork(&worker, start, &started).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  // The scheme's name is case-insensitive (RFC 7235 section 2.1).
  for (const char* scheme : {"bearer first-token", "BEARER  first-token"}) {
    grpc::ClientContext lower;
    lower.AddMetadata("authorization", scheme);
    v1::ListJobsResponse listed;
    const grpc::Status s = stub->ListJobs(&lower, request, &listed);
    EXPECT_TRUE(s.ok()) << scheme << ": " << s.error_message();
  }
}

// Beyond loopback the API is never open by accident: neither tokens nor TLS stops the start,
// unless --allow-insecure says so; either one lets it start.
TEST_F(SecurityTest, ListeningBeyondLoopbackNeedsProtection) {
  const std::string data = (dir_.path() / "data").string();
  const auto open = RunCommand({WHEELWEARD_BINARY, "--listen", "0.0.0.0:0", "--data-dir", data});
  EXPECT_EQ(open.exit_code, 1);
  EXPECT_THAT(open.err, HasSubstr("--listen 0.0.0.0:0: beyond loopback"));
  EXPECT_THAT(open.err, HasSubstr("--allow-insecure"));
  EXPECT_EQ(std::count(open.err.begin(), open.err.end(), '\n'), 1) << open.err;

  // DaemonProcess listens on 127.0.0.1 unless told otherwise; the last --listen counts.
  auto insecure = Daemon({"--listen", "0.0.0.0:0", "--allow-insecure"});
  const auto health = Cli(*insecure, {"health"});
  EXPECT_EQ(health.exit_code, 0) << health.err;
  EXPECT_THAT(Slurp(insecure->log_path()), HasSubstr("plaintext beyond loopback"));
  insecure.reset();

  const std::string tokens = File("tokens", "a-token\n");
  std::filesystem::permissions(
      tokens, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  auto with_tokens = Daemon({"--listen", "0.0.0.0:0", "--auth-token-file", tokens});
  const auto jobs = Cli(*with_tokens, {"--token-file", tokens, "jobs", "--json"});
  EXPECT_EQ(jobs.exit_code, 0) << jobs.err;
  EXPECT_THAT(Slurp(with_tokens->log_path()), Not(HasSubstr("readable by other users")));
}

// A token file others can read works, with a warning in the log.
TEST_F(SecurityTest, AWorldReadableTokenFileIsWarnedOf) {
  const std::string tokens = File("tokens", "a-token\n");
  std::filesystem::permissions(tokens, std::filesystem::perms::others_read,
                               std::filesystem::perm_options::add);
  auto d = Daemon({"--auth-token-file", tokens});
  EXPECT_THAT(Slurp(d->log_path()), HasSubstr("readable by other users (chmod 600 it)"));
}

// TLS with a certificate of a test CA: a client trusting that CA talks to it, a plaintext one
// cannot.
TEST_F(SecurityTest, TlsHandshakeWithATestCa) {
  auto d = Daemon({"--tls-cert", Pki("server.pem"), "--tls-key", Pki("server.key")});
  const auto tls = Cli(*d, {"--tls-ca", Pki("ca.pem"), "submit", kQuickstart, "--watch"});
  EXPECT_EQ(tls.exit_code, 0) << tls.err;
  EXPECT_THAT(tls.out, HasSubstr("SUCCEEDED"));
  const auto plain = Cli(*d, {"jobs"});
  EXPECT_EQ(plain.exit_code, 3);
  // A client trusting another CA refuses the server.
  const auto other = Cli(*d, {"--tls-ca", Pki("client.pem"), "jobs"});
  EXPECT_EQ(other.exit_code, 3);
}

// With --tls-client-ca the daemon wants a client certificate signed by that CA.
TEST_F(SecurityTest, ClientCertificatesWhenAsked) {
  auto d = Daemon({"--tls-cert", Pki("server.pem"), "--tls-key", Pki("server.key"),
                   "--tls-client-ca", Pki("ca.pem")});
  const auto anonymous = Cli(*d, {"--tls-ca", Pki("ca.pem"), "jobs"});
  EXPECT_EQ(anonymous.exit_code, 3);
  const auto known = Cli(*d, {"--tls-ca", Pki("ca.pem"), "--tls-cert", Pki("client.pem"),
                              "--tls-key", Pki("client.key"), "jobs", "--json"});
  EXPECT_EQ(known.exit_code, 0) << known.err;
  EXPECT_EQ(known.out, "[]\n");
  const auto half = Cli(*d, {"--tls-ca", Pki("ca.pem"), "--tls-cert", Pki("client.pem"), "jobs"});
  EXPECT_EQ(half.exit_code, 2);
  EXPECT_THAT(half.err, HasSubstr("--tls-cert and --tls-key: give both"));
}

// Settings that cannot work stop the daemon at start with one line naming the flag.
TEST_F(SecurityTest, BadSecuritySettingsStopTheStart) {
  const std::string data = (dir_.path() / "data").string();
  const auto not_pem =
      RunCommand({WHEELWEARD_BINARY, "--listen", "127.0.0.1:0", "--data-dir", data, "--tls-cert",
                  File("cert.txt", "hello"), "--tls-key", File("key.txt", "hello")});
  EXPECT_EQ(not_pem.exit_code, 1);
  EXPECT_THAT(not_pem.err, HasSubstr("--tls-cert: "));
  EXPECT_THAT(not_pem.err, HasSubstr("is not a PEM file"));
  const auto no_tokens = RunCommand({WHEELWEARD_BINARY, "--listen", "127.0.0.1:0", "--data-dir",
                                     data, "--auth-token-file", File("empty", "# none\n")});
  EXPECT_EQ(no_tokens.exit_code, 1);
  EXPECT_THAT(no_tokens.err, HasSubstr("holds no token"));
  const auto ca_only = RunCommand({WHEELWEARD_BINARY, "--listen", "127.0.0.1:0", "--data-dir", data,
                                   "--tls-client-ca", Pki("ca.pem")});
  EXPECT_EQ(ca_only.exit_code, 1);
  EXPECT_THAT(ca_only.err, HasSubstr("--tls-client-ca: needs --tls-cert and --tls-key"));
}

}  // namespace
}  // namespace wheelwear::testing
