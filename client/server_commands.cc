// Commands about the daemon itself: health, version, services.
#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "client/call.h"
#include "client/cli.h"
#include "client/connection.h"
#include "wheelwear/v1/service.grpc.pb.h"
#include "wheelwear/version.h"

namespace wheelwear::client {
namespace {

std::chrono::milliseconds Timeout(const GlobalOptions& global) {
  return std::chrono::milliseconds(static_cast<long>(global.timeout_s * 1000.0));
}

[[noreturn]] void Unreachable(const std::string& address, const grpc::Status& status) {
  throw CallError(address, status);
}

}  // namespace

void RegisterServerCommands(CLI::App& app, const GlobalOptions& global) {
  auto* health = app.add_subcommand("health", "Ask the daemon for its health (grpc.health.v1)");
  health->footer(
      "Example:\n  wheelwear health --server 127.0.0.1:50651\n"
      "Prints SERVING and exits 0 when the daemon serves; exits 3 when it does not.");
  health->callback([&global]() {
    const std::string address = ResolveServerAddress(global.server);
    auto channel = MakeChannel(address, global);
    std::string serving;
    grpc::Status status = CheckHealth(*channel, Timeout(global), &serving);
    if (!status.ok()) Unreachable(address, status);
    std::cout << serving << "\n";
    if (serving != "SERVING") throw CommandError{kExitUnreachable, "server is " + serving};
  });

  auto* version = app.add_subcommand("version", "Versions of this CLI and of the daemon");
  auto version_json = std::make_shared<bool>(false);  // outlives this function, like the App
  version->add_flag("--json", *version_json, "one JSON object");
  version->footer("Example:\n  wheelwear version --json");
  version->callback([&global, version_json]() {
    const std::string address = ResolveServerAddress(global.server);
    auto channel = MakeChannel(address, global);
    auto stub = wheelwear::v1::Wheelwear::NewStub(channel);
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + Timeout(global));
    wheelwear::v1::ServerInfo info;
    grpc::Status status = stub->GetServerInfo(&context, {}, &info);
    if (!status.ok()) Unreachable(address, status);
    if (*version_json) {
      nlohmann::json j = {{"client_version", kVersion},
                          {"server_version", info.version()},
                          {"api_version", info.api_version()},
                          {"database_schema_version", info.database_schema_version()},
                          {"server", address}};
      std::cout << j.dump() << "\n";
    } else {
      std::cout << "wheelwear " << kVersion << " (client)\n"
                << "wheelweard " << info.version() << " at " << address << ", API "
                << info.api_version() << ", database schema " << info.database_schema_version()
                << "\n";
    }
  });

  auto* services = app.add_subcommand("services", "List the daemon's gRPC services (reflection)");
  services->footer("Example:\n  wheelwear services");
  services->callback([&global]() {
    const std::string address = ResolveServerAddress(global.server);
    auto channel = MakeChannel(address, global);
    std::vector<std::string> names;
    grpc::Status status = ListServices(*channel, Timeout(global), &names);
    if (!status.ok()) Unreachable(address, status);
    for (const auto& n : names) std::cout << n << "\n";
  });

  auto* status = app.add_subcommand(
      "status", "What the daemon is doing: queue, running jobs, throughput, limits");
  auto status_json = std::make_shared<bool>(false);
  status->add_flag("--json", *status_json, "one JSON object");
  status->footer("Example:\n  wheelwear status --json");
  status->callback([&global, status_json]() {
    const Call call = Connect(global);
    const auto s =
        call.Unary(&wheelwear::v1::Wheelwear::Stub::GetStatus, wheelwear::v1::GetStatusRequest{});
    nlohmann::json by_state = nlohmann::json::object();
    for (const auto& [k, v] : s.jobs_by_state()) by_state[k] = v;
    if (*status_json) {
      const auto& l = s.limits();
      const auto& w = s.writer();
      std::cout << nlohmann::json{{"executor", s.executor()},
                                  {"workers", s.workers()},
                                  {"queue_length", s.queue_length()},
                                  {"running", s.running()},
                                  {"jobs_by_state", by_state},
                                  {"jobs_ended_recently", s.jobs_ended_recently()},
                                  {"jobs_per_minute", s.jobs_per_minute()},
                                  {"simulated_s_per_wall_s", s.simulated_s_per_wall_s()},
                                  {"uptime_s", s.uptime_s()},
                                  {"limits",
                                   {{"max_queue", l.max_queue()},
                                    {"max_sweep_jobs", l.max_sweep_jobs()},
                                    {"max_profile_points", l.max_profile_points()},
                                    {"max_simulated_time_s", l.max_simulated_time_s()},
                                    {"max_message_bytes", l.max_message_bytes()},
                                    {"max_job_bytes", l.max_job_bytes()},
                                    {"max_database_bytes", l.max_database_bytes()}}},
                                  {"writer",
                                   {{"queued", w.queued()},
                                    {"max_queued", w.max_queued()},
                                    {"committed", w.committed()},
                                    {"batches", w.batches()},
                                    {"coalesced", w.coalesced()},
                                    {"dropped", w.dropped()},
                                    {"producers_wait_s", w.producers_wait_s()}}},
                                  {"storage_fault", s.storage_fault()},
                                  {"storage_fault_s", s.storage_fault_s()},
                                  {"database_bytes", s.database_bytes()}}
                       .dump()
                << "\n";
      return;
    }
    if (!s.storage_fault().empty()) {
      std::printf("STORAGE FULL for %.0f s, running jobs waiting: %s\n", s.storage_fault_s(),
                  s.storage_fault().c_str());
    }
    std::printf("executor %s, %u workers, up %.0f s\n", s.executor().c_str(), s.workers(),
                s.uptime_s());
    std::printf("queue %u, running %u; stored:", s.queue_length(), s.running());
    for (const auto& [k, v] : s.jobs_by_state()) std::printf(" %s %u", k.c_str(), v);
    std::printf("\nlast 10 min: %u jobs ended, %.2f jobs/min, %.2f simulated s per s\n",
                s.jobs_ended_recently(), s.jobs_per_minute(), s.simulated_s_per_wall_s());
    const auto& w = s.writer();
    std::printf(
        "event writer: %llu queued (at most %llu), %llu written in %llu transactions, "
        "%llu progress coalesced, %llu dropped, runs waited %.2f s\n",
        static_cast<unsigned long long>(w.queued()),
        static_cast<unsigned long long>(w.max_queued()),
        static_cast<unsigned long long>(w.committed()),
        static_cast<unsigned long long>(w.batches()),
        static_cast<unsigned long long>(w.coalesced()),
        static_cast<unsigned long long>(w.dropped()), w.producers_wait_s());
    const auto& l = s.limits();
    std::printf("database: %.1f MB in use", 1e-6 * static_cast<double>(s.database_bytes()));
    if (l.max_database_bytes() > 0) {
      std::printf(" of %.1f MB", 1e-6 * static_cast<double>(l.max_database_bytes()));
    }
    if (l.max_job_bytes() > 0) {
      std::printf(", %.1f MB per job at most", 1e-6 * static_cast<double>(l.max_job_bytes()));
    }
    std::printf("\n");
  });
}

}  // namespace wheelwear::client
