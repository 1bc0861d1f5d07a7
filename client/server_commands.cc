// Commands about the daemon itself: health, version, services.
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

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
  throw CommandError{kExitUnreachable,
                     "server " + address + " unreachable or refused: " + status.error_message()};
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
}

}  // namespace wheelwear::client
