// The real wheelweard on a free loopback port with a temporary data dir, checked through the real
// wheelwear CLI and through a gRPC client of our own.
#include <signal.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <thread>

#include <gmock/gmock.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include "client/connection.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "storage/database.h"
#include "tests/integration/process.h"
#include "wheelwear/v1/service.grpc.pb.h"
#include "wheelwear/version.h"

namespace wheelwear::testing {
namespace {

using ::testing::Contains;
using ::testing::HasSubstr;

class DaemonTest : public ::testing::Test {
 protected:
  void SetUp() override {
    daemon_ = std::make_unique<DaemonProcess>(WHEELWEARD_BINARY, dir_.path() / "data");
    ASSERT_TRUE(daemon_->started()) << "wheelweard did not start; see " << daemon_->log_path();
  }

  CommandResult Cli(std::vector<std::string> args) {
    args.insert(args.begin(), WHEELWEAR_BINARY);
    return RunCommand(args);
  }

  TempDir dir_;
  std::unique_ptr<DaemonProcess> daemon_;
};

// One daemon per data dir: a second one on the same folder stops at start with one line naming
// the first's pid, and the first goes on serving; once the first has stopped, the folder is
// free again (the kernel releases the lock however a daemon ends: here by SIGKILL).
TEST_F(DaemonTest, ASecondDaemonOnTheSameDataDirIsRefused) {
  const auto second = RunCommand({WHEELWEARD_BINARY, "--listen", "127.0.0.1:0", "--data-dir",
                                  (dir_.path() / "data").string()});
  EXPECT_EQ(second.exit_code, 1);
  EXPECT_THAT(second.err, HasSubstr("in use by another wheelweard"));
  EXPECT_THAT(second.err, HasSubstr("(pid " + std::to_string(daemon_->pid()) + ")"));
  EXPECT_EQ(std::count(second.err.begin(), second.err.end(), '\n'), 1) << second.err;
  const auto health = Cli({"--server", daemon_->address(), "health"});
  EXPECT_EQ(health.out, "SERVING\n") << health.err;

  daemon_->Stop(SIGKILL);
  DaemonProcess next(WHEELWEARD_BINARY, dir_.path() / "data");
  EXPECT_TRUE(next.started()) << Slurp(next.log_path());
}

TEST_F(DaemonTest, HealthIsServingThroughTheCli) {
  const auto r = Cli({"--server", daemon_->address(), "health"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "SERVING\n");
  // Global options after the subcommand, as users write them.
  const auto after = Cli({"health", "--server", daemon_->address(), "--timeout", "5"});
  EXPECT_EQ(after.exit_code, 0) << after.err;
  EXPECT_EQ(after.out, "SERVING\n");
  const auto nested = Cli({"profiles", "list", "--json", "--server", daemon_->address()});
  EXPECT_EQ(nested.exit_code, 0) << nested.err;
}

// `wheelset-contact` answers the same through the daemon's EvaluateWheelsetContact as in process,
// to the byte, a profile file included (sent inline); bad input is refused naming the field.
TEST_F(DaemonTest, WheelsetContactThroughTheDaemonIsTheLocalOne) {
  const auto shown = Cli({"profiles", "show", "aar-1in20", "--format", "txt"});
  ASSERT_EQ(shown.exit_code, 0) << shown.err;
  const auto file = dir_.path() / "wheel.txt";
  std::ofstream(file) << shown.out;
  const std::vector<std::string> args = {"wheelset-contact",
                                         "--wheel",
                                         file.string(),
                                         "--shift-m",
                                         "0.008",
                                         "--yaw-rad",
                                         "0.004",
                                         "--vertical-load-n",
                                         "60000",
                                         "--speed-m-per-s",
                                         "20",
                                         "--format",
                                         "json"};
  const auto local = Cli(args);
  ASSERT_EQ(local.exit_code, 0) << local.err;
  std::vector<std::string> remote_args = args;
  remote_args.insert(remote_args.begin(), {"--server", daemon_->address()});
  const auto remote = Cli(remote_args);
  ASSERT_EQ(remote.exit_code, 0) << remote.err;
  EXPECT_EQ(remote.out, local.out);
  const auto j = nlohmann::json::parse(local.out);
  ASSERT_GE(j["left"]["patches"].size(), 1u);
  EXPECT_NEAR(j["left"]["vertical_force_n"].get<double>(), 60000.0, 1e-3);
  EXPECT_EQ(j["left"]["patches"][0]["model"], "HERTZ");

  const auto bad = Cli({"--server", daemon_->address(), "wheelset-contact", "--shift-m", "0",
                        "--vertical-load-n", "-5", "--speed-m-per-s", "20"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("vertical_load_n: must be in (0, 1e7] N"));
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
}

TEST_F(DaemonTest, CliReadsTheServerFromTheEnvironment) {
  const auto r = RunCommand({WHEELWEAR_BINARY, "health"}, std::chrono::seconds(30),
                            {"WHEELWEAR_SERVER=" + daemon_->address()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "SERVING\n");
}

TEST_F(DaemonTest, HealthAndReflectionThroughAGrpcClient) {
  auto channel = grpc::CreateChannel(daemon_->address(), grpc::InsecureChannelCredentials());
  auto health = grpc::health::v1::Health::NewStub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  grpc::health::v1::HealthCheckRequest request;
  grpc::health::v1::HealthCheckResponse response;
  ASSERT_TRUE(health->Check(&context, request, &response).ok());
  EXPECT_EQ(response.status(), grpc::health::v1::HealthCheckResponse::SERVING);
  // The API by its own name, as a probe configured per service asks.
  grpc::ClientContext named_context;
  named_context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  grpc::health::v1::HealthCheckRequest named;
  named.set_service("wheelwear.v1.Wheelwear");
  ASSERT_TRUE(health->Check(&named_context, named, &response).ok());
  EXPECT_EQ(response.status(), grpc::health::v1::HealthCheckResponse::SERVING);

  std::vector<std::string> services;
  const grpc::Status s = client::ListServices(*channel, std::chrono::seconds(10), &services);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_THAT(services, Contains("wheelwear.v1.Wheelwear"));
  EXPECT_THAT(services, Contains("grpc.health.v1.Health"));
}

// A daemon slow to answer (stopped here; a loaded machine in practice) is waited for as long as
// --timeout allows. gRPC 1.51 takes its channel argument min_reconnect_backoff_ms as the time
// a connection attempt may wait for the server's SETTINGS frame: set to 100 ms, a call failed
// ("connection attempt timed out before receiving SETTINGS frame") whenever the daemon took
// longer than that to accept a connection.
TEST_F(DaemonTest, ASlowDaemonIsWaitedForWithinTheTimeout) {
  ASSERT_EQ(kill(daemon_->pid(), SIGSTOP), 0);
  std::thread resume([pid = daemon_->pid()] {
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    kill(pid, SIGCONT);
  });
  const auto r = Cli({"--server", daemon_->address(), "--timeout", "20", "health"});
  resume.join();
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "SERVING\n");
}

TEST_F(DaemonTest, ServicesAndVersionThroughTheCli) {
  const auto services = Cli({"--server", daemon_->address(), "services"});
  EXPECT_EQ(services.exit_code, 0) << services.err;
  EXPECT_THAT(services.out, HasSubstr("wheelwear.v1.Wheelwear\n"));
  EXPECT_THAT(services.out, HasSubstr("grpc.reflection.v1alpha.ServerReflection\n"));

  const auto version = Cli({"--server", daemon_->address(), "version", "--json"});
  EXPECT_EQ(version.exit_code, 0) << version.err;
  EXPECT_THAT(version.out, HasSubstr(std::string("\"server_version\":\"") + kVersion + "\""));
  EXPECT_THAT(version.out, HasSubstr("\"database_schema_version\":" +
                                     std::to_string(storage::Database::kSchemaVersion)));
}

// `wheelwear contact` answers alike through the daemon (--server) and in process, to the byte:
// the table, the JSON with the exact theory beside FASTSIM, and the slip/work map, which needs
// the response's cells. One conversion (api/contact) serves both.
TEST_F(DaemonTest, TheContactCommandWritesTheSameThroughTheDaemonAsInProcess) {
  const std::vector<std::string> patch = {
      "contact", "--normal-force-n", "44482",  "--mu",  "0.6",   "--creep-x", "0.0019", "--creep-y",
      "0.0011",  "--spin-per-m",     "0.4724", "--a-m", "0.008", "--b-m",     "0.004"};
  auto with = [&](std::vector<std::string> head, std::vector<std::string> tail) {
    head.insert(head.end(), patch.begin(), patch.end());
    head.insert(head.end(), tail.begin(), tail.end());
    return head;
  };
  const std::vector<std::string> remote = {"--server", daemon_->address()};
  for (const std::vector<std::string>& tail :
       {std::vector<std::string>{}, std::vector<std::string>{"--json", "--exact", "4"},
        std::vector<std::string>{"--grid", "8x6", "--exact", "4"}}) {
    const auto local = Cli(with({}, tail));
    const auto served = Cli(with(remote, tail));
    ASSERT_EQ(local.exit_code, 0) << local.err;
    ASSERT_EQ(served.exit_code, 0) << served.err;
    EXPECT_EQ(local.out, served.out);
  }
  const std::string local_map = (dir_.path() / "local.svg").string();
  const std::string served_map = (dir_.path() / "served.svg").string();
  ASSERT_EQ(Cli(with({}, {"--map", local_map})).exit_code, 0);
  ASSERT_EQ(Cli(with(remote, {"--map", served_map})).exit_code, 0);
  const std::string map = Slurp(local_map);
  EXPECT_THAT(map, HasSubstr("<svg"));
  EXPECT_EQ(map, Slurp(served_map));
  // A bad input is refused alike, naming the API's field.
  const auto bad_local = Cli(with({}, {"--exact", "1"}));
  const auto bad_served = Cli(with(remote, {"--exact", "1"}));
  EXPECT_EQ(bad_local.exit_code, 2);
  EXPECT_EQ(bad_served.exit_code, 2);
  EXPECT_THAT(bad_local.err, HasSubstr("exact_elements_across: must be 0 or 2-100"));
  EXPECT_THAT(bad_served.err, HasSubstr("exact_elements_across: must be 0 or 2-100"));
}

// `wheelwear geometry` asks ComputeContactGeometry: through the daemon (--server) it writes what it
// writes in process, byte for byte, for the table, the JSON (two-point rows with their second
// point, each wheel's own radius, no smoothing) and the plot; bad input is named as the option.
TEST_F(DaemonTest, TheGeometryCommandWritesTheSameThroughTheDaemonAsInProcess) {
  const std::vector<std::string> remote = {"--server", daemon_->address()};
  auto run = [&](std::vector<std::string> args, bool served) {
    args.insert(args.begin(), "geometry");
    if (served) args.insert(args.begin(), remote.begin(), remote.end());
    return Cli(args);
  };
  const std::vector<std::vector<std::string>> cases = {
      {"--wheel", "s1002", "--rail", "uic60", "--setup", "en", "--format", "json"},
      {"--wheel", "heumann", "--left-nominal-radius-m", "0.42", "--right-nominal-radius-m", "0.418",
       "--smooth-mm", "0", "--no-roll", "--format", "json"},
      {"--no-roll", "--shift-step-m", "0.0005"}};
  for (const auto& args : cases) {
    const auto local = run(args, false);
    const auto served = run(args, true);
    ASSERT_EQ(local.exit_code, 0) << local.err;
    ASSERT_EQ(served.exit_code, 0) << served.err;
    EXPECT_EQ(local.out, served.out);
  }
  // S1002 on UIC60 runs onto its flange with the tread still touching: two-point rows, whose
  // second point lies elsewhere on the wheel.
  const auto j = nlohmann::json::parse(run(cases[0], true).out);
  int two_point = 0;
  for (const auto& row : j.at("rows")) {
    for (const char* side : {"left", "right"}) {
      const auto& p = row.at(side);
      if (!p.at("two_point").get<bool>()) continue;
      ++two_point;
      EXPECT_GE(p.at("second").at("gap_m").get<double>(), 0.0);
      EXPECT_NE(p.at("second").at("wheel_y_m").get<double>(), p.at("wheel_y_m").get<double>());
    }
  }
  EXPECT_GT(two_point, 0);
  // Each wheel's own radius is the one used, and echoed.
  const auto own = nlohmann::json::parse(run(cases[1], true).out);
  EXPECT_DOUBLE_EQ(own.at("track").at("left_nominal_radius_m").get<double>(), 0.42);
  EXPECT_DOUBLE_EQ(own.at("track").at("right_nominal_radius_m").get<double>(), 0.418);
  const auto alike = nlohmann::json::parse(
      run({"--wheel", "heumann", "--smooth-mm", "0", "--no-roll", "--format", "json"}, true).out);
  // Held level, the wheels touch where they would with equal radii: every row's radius
  // difference is larger by the wheels' own 2 mm.
  for (size_t i = 0; i < alike.at("rows").size(); i += 30) {
    EXPECT_NEAR(own.at("rows").at(i).at("delta_r_m").get<double>() -
                    alike.at("rows").at(i).at("delta_r_m").get<double>(),
                0.002, 1e-12)
        << i;
  }

  const std::string local_plot = (dir_.path() / "local.svg").string();
  const std::string served_plot = (dir_.path() / "served.svg").string();
  ASSERT_EQ(run({"--plot", local_plot}, false).exit_code, 0);
  ASSERT_EQ(run({"--plot", served_plot}, true).exit_code, 0);
  EXPECT_THAT(Slurp(local_plot), HasSubstr("<svg"));
  EXPECT_EQ(Slurp(local_plot), Slurp(served_plot));
  for (bool served : {false, true}) {
    const auto bad = run({"--rail-gauge-m", "3"}, served);
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_THAT(bad.err, HasSubstr("--rail-gauge-m: must be in (0.5, 2) m (got 3)")) << served;
  }
}

// EvaluateContact answers what `wheelwear contact` prints for the same case.
TEST_F(DaemonTest, EvaluateContactAnswersAsTheCli) {
  auto channel = grpc::CreateChannel(daemon_->address(), grpc::InsecureChannelCredentials());
  auto stub = wheelwear::v1::Wheelwear::NewStub(channel);
  wheelwear::v1::EvaluateContactRequest request;
  request.set_normal_force_n(44482);
  request.set_friction_coefficient(0.6);
  request.set_creep_x(0.0019);
  request.set_creep_y(0.0011);
  request.set_spin_per_m(0.4724);
  request.mutable_ellipse()->set_a_m(0.008);
  request.mutable_ellipse()->set_b_m(0.004);
  wheelwear::v1::EvaluateContactResponse response;
  grpc::ClientContext context;
  ASSERT_TRUE(stub->EvaluateContact(&context, request, &response).ok());

  const auto cli = Cli({"contact", "--normal-force-n", "44482", "--mu", "0.6", "--creep-x",
                        "0.0019", "--creep-y", "0.0011", "--spin-per-m", "0.4724", "--a-m", "0.008",
                        "--b-m", "0.004", "--json"});
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  const auto j = nlohmann::json::parse(cli.out);
  EXPECT_DOUBLE_EQ(response.fx_n(), j["fx_n"].get<double>());
  EXPECT_DOUBLE_EQ(response.fy_n(), j["fy_n"].get<double>());
  EXPECT_DOUBLE_EQ(response.mz_n_m(), j["mz_n_m"].get<double>());
  EXPECT_DOUBLE_EQ(response.k_hat(), j["k_hat"].get<double>());
  EXPECT_EQ(response.strips_size(), static_cast<int>(j["strips"].size()));

  // The Hertz data with a contact angle, as `wheelwear contact --contact-angle-deg`.
  wheelwear::v1::EvaluateContactRequest flange;
  flange.set_normal_force_n(40000);
  flange.set_creep_x(0.001);
  flange.mutable_hertz()->set_rolling_radius_m(0.42);
  flange.mutable_hertz()->set_wheel_transverse_radius_m(-0.05);
  flange.mutable_hertz()->set_rail_transverse_radius_m(0.015);
  flange.mutable_hertz()->set_contact_angle_rad(70.0 * M_PI / 180.0);
  grpc::ClientContext flange_context;
  ASSERT_TRUE(stub->EvaluateContact(&flange_context, flange, &response).ok());
  const auto flange_cli =
      Cli({"contact", "--normal-force-n", "40000", "--creep-x", "0.001", "--rolling-radius-m",
           "0.42", "--wheel-transverse-radius-m", "-0.05", "--rail-transverse-radius-m", "0.015",
           "--contact-angle-deg", "70", "--json"});
  ASSERT_EQ(flange_cli.exit_code, 0) << flange_cli.err;
  const auto f = nlohmann::json::parse(flange_cli.out);
  EXPECT_NEAR(response.a_m(), f["a_m"].get<double>(), 1e-12);
  EXPECT_NEAR(response.b_m(), f["b_m"].get<double>(), 1e-12);
  flange.mutable_hertz()->set_contact_angle_rad(1.6);
  grpc::ClientContext bad_context;
  const grpc::Status bad = stub->EvaluateContact(&bad_context, flange, &response);
  EXPECT_EQ(bad.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(bad.error_message(), HasSubstr("contact_angle_rad"));
}

TEST_F(DaemonTest, EvaluateContactRejectsBadInputNamingTheField) {
  auto channel = grpc::CreateChannel(daemon_->address(), grpc::InsecureChannelCredentials());
  auto stub = wheelwear::v1::Wheelwear::NewStub(channel);
  // A valid request but for one change at a time.
  auto answer = [&](void (*change)(wheelwear::v1::EvaluateContactRequest*)) {
    wheelwear::v1::EvaluateContactRequest request;
    request.set_normal_force_n(5e4);
    request.mutable_ellipse()->set_a_m(0.005);
    request.mutable_ellipse()->set_b_m(0.005);
    change(&request);
    wheelwear::v1::EvaluateContactResponse response;
    grpc::ClientContext context;
    return stub->EvaluateContact(&context, request, &response);
  };
  const struct {
    void (*change)(wheelwear::v1::EvaluateContactRequest*);
    grpc::StatusCode code;
    const char* message;
  } cases[] = {
      {[](wheelwear::v1::EvaluateContactRequest* r) { r->set_normal_force_n(-1); },
       grpc::StatusCode::INVALID_ARGUMENT, "normal_force_n"},
      {[](wheelwear::v1::EvaluateContactRequest* r) {
         r->set_creep_force_model(static_cast<wheelwear::v1::CreepForceModel>(9));
       },
       grpc::StatusCode::INVALID_ARGUMENT, "creep_force_model: must be CREEP_FORCE_MODEL_"},
      // Finite, but far beyond rolling, where FASTSIM's tractions would overflow to NaN.
      {[](wheelwear::v1::EvaluateContactRequest* r) { r->set_creep_x(1e300); },
       grpc::StatusCode::INVALID_ARGUMENT, "creep_x: must be finite and at most 1e3 in size"},
      // Beyond the exact correction's grids (made per grid, FASTSIM on each of its 12,012 nodes).
      {[](wheelwear::v1::EvaluateContactRequest* r) {
         r->set_grid_nx(200);
         r->set_grid_ny(100);
       },
       grpc::StatusCode::INVALID_ARGUMENT, "grid_nx, grid_ny: at most 10000 cells"},
      {[](wheelwear::v1::EvaluateContactRequest* r) {
         r->mutable_hertz()->set_rolling_radius_m(0.42);
         r->mutable_hertz()->set_wheel_transverse_radius_m(-0.2);
         r->mutable_hertz()->set_rail_transverse_radius_m(0.3);
       },
       grpc::StatusCode::FAILED_PRECONDITION, "conformal"},
  };
  for (const auto& c : cases) {
    const grpc::Status s = answer(c.change);
    EXPECT_EQ(s.error_code(), c.code) << c.message;
    EXPECT_THAT(s.error_message(), HasSubstr(c.message));
  }
  EXPECT_TRUE(answer([](wheelwear::v1::EvaluateContactRequest*) {}).ok());
}

// ComputeContactGeometry answers what `wheelwear geometry --format json` prints for the same
// wheelset, and names the field of bad input.
TEST_F(DaemonTest, ComputeContactGeometryAnswersAsTheCli) {
  auto stub = wheelwear::v1::Wheelwear::NewStub(
      grpc::CreateChannel(daemon_->address(), grpc::InsecureChannelCredentials()));
  wheelwear::v1::ComputeContactGeometryRequest request;
  request.mutable_left_wheel()->set_name("aar-1in20");
  request.mutable_left_rail()->set_name("rail-132re");
  wheelwear::v1::ComputeContactGeometryResponse response;
  {
    grpc::ClientContext context;
    const grpc::Status s = stub->ComputeContactGeometry(&context, request, &response);
    ASSERT_TRUE(s.ok()) << s.error_message();
  }
  const auto cli =
      Cli({"geometry", "--wheel", "aar-1in20", "--rail", "rail-132re", "--format", "json"});
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  const auto j = nlohmann::json::parse(cli.out);
  ASSERT_EQ(static_cast<size_t>(response.rows_size()), j.at("rows").size());
  ASSERT_EQ(response.rows_size(), 301);  // +/-15 mm in steps of 0.1 mm, the defaults
  for (int i = 0; i < response.rows_size(); i += 25) {
    const auto& row = response.rows(i);
    const auto& ref = j.at("rows").at(static_cast<size_t>(i));
    EXPECT_DOUBLE_EQ(row.y_w_m(), ref.at("y_w_m").get<double>());
    EXPECT_DOUBLE_EQ(row.roll_rad(), ref.at("roll_rad").get<double>());
    EXPECT_DOUBLE_EQ(row.delta_r_m(), ref.at("delta_r_m").get<double>());
    EXPECT_DOUBLE_EQ(row.left().contact_angle_rad(),
                     ref.at("left").at("contact_angle_rad").get<double>());
    EXPECT_EQ(row.right().flange_contact(), ref.at("right").at("flange_contact").get<bool>());
  }
  EXPECT_DOUBLE_EQ(response.flange_contact_onset_left_m(),
                   j.at("flange_contact_onset_m").at("left").get<double>());
  ASSERT_EQ(static_cast<size_t>(response.equivalent_conicity_size()),
            j.at("equivalent_conicity").size());
  EXPECT_DOUBLE_EQ(response.equivalent_conicity(0).conicity(),
                   j.at("equivalent_conicity").at(0).at("conicity").get<double>());
  // The track used, every field set: the thesis' US set-up by default.
  EXPECT_NEAR(response.track().rail_gauge_m(), 56.5 * 0.0254, 1e-9);
  EXPECT_NEAR(response.track().wheelset_gauge_m(), 53.0 * 0.0254, 1e-9);
  EXPECT_NEAR(response.track().nominal_rolling_radius_m(), 16.5 * 0.0254, 1e-9);
  EXPECT_NEAR(response.track().rail_cant_rad(), std::atan(1.0 / 40), 1e-6);

  const auto refused = [&](const wheelwear::v1::ComputeContactGeometryRequest& bad) {
    grpc::ClientContext context;
    wheelwear::v1::ComputeContactGeometryResponse ignored;
    return stub->ComputeContactGeometry(&context, bad, &ignored);
  };
  auto wide = request;
  wide.set_max_shift_m(0.2);
  EXPECT_EQ(refused(wide).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(refused(wide).error_message(), HasSubstr("max_shift_m"));
  auto unknown = request;
  unknown.mutable_left_wheel()->set_name("no-such-wheel");
  EXPECT_THAT(refused(unknown).error_message(), HasSubstr("left_wheel.name: no profile named"));
  auto rail_as_wheel = request;
  rail_as_wheel.mutable_right_wheel()->set_name("rail-132re");
  EXPECT_THAT(refused(rail_as_wheel).error_message(), HasSubstr("right_wheel.name"));
}

TEST_F(DaemonTest, TimeHistoryOfAnUnknownJobIsNotFound) {
  auto stub = wheelwear::v1::Wheelwear::NewStub(
      grpc::CreateChannel(daemon_->address(), grpc::InsecureChannelCredentials()));
  grpc::ClientContext context;
  wheelwear::v1::GetTimeHistoryRequest request;
  request.set_job_id("j-nope");
  auto reader = stub->GetTimeHistory(&context, request);
  wheelwear::v1::HistoryChunk chunk;
  while (reader->Read(&chunk)) {
  }
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::NOT_FOUND);
}

TEST_F(DaemonTest, CreatesTheDatabaseWithItsSchemaVersion) {
  const auto file = dir_.path() / "data" / "wheelwear.db";
  ASSERT_TRUE(std::filesystem::exists(file));
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "PRAGMA user_version", -1, &stmt, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(stmt, 0), storage::Database::kSchemaVersion);
  sqlite3_finalize(stmt);
  sqlite3_close(db);
}

TEST_F(DaemonTest, StopsCleanlyOnSigtermAndSigint) {
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(daemon_->Stop(SIGTERM, std::chrono::seconds(5)), 0);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));

  DaemonProcess second(WHEELWEARD_BINARY, dir_.path() / "data");
  ASSERT_TRUE(second.started());
  EXPECT_EQ(second.Stop(SIGINT, std::chrono::seconds(5)), 0);
}

TEST(DaemonCli, UnreachableServerExitsThree) {
  // Port 1 on loopback: nothing listens there.
  const auto r =
      RunCommand({WHEELWEAR_BINARY, "--server", "127.0.0.1:1", "--timeout", "2", "health"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("wheelwear: server 127.0.0.1:1 unreachable"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(DaemonCli, BadUsageExitsTwo) {
  const auto r = RunCommand({WHEELWEAR_BINARY, "no-such-command"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("wheelwear: "));
}

TEST(DaemonStartup, RefusesADataDirItCannotUse) {
  TempDir dir;
  const auto blocker = dir.path() / "file";
  std::ofstream(blocker) << "not a folder";
  const auto r = RunCommand(
      {WHEELWEARD_BINARY, "--listen", "127.0.0.1:0", "--data-dir", (blocker / "data").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("cannot create data directory"));
}

}  // namespace
}  // namespace wheelwear::testing
