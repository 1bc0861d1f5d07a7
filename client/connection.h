// How the CLI reaches the daemon: the address (flag, then $WHEELWEAR_SERVER, then the default)
// and the calls every command shares.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "client/cli.h"

namespace wheelwear::client {

// `flag` if set, else $WHEELWEAR_SERVER, else 127.0.0.1 and the daemon's default port.
std::string ResolveServerAddress(const std::optional<std::string>& flag);

// Whether --server (`flag`, even empty) or $WHEELWEAR_SERVER is given.
bool DaemonNamed(const std::optional<std::string>& flag);

// A channel to `address` with the security of `global`: TLS when a CA is given (and a client
// certificate when one is), a bearer token on every call when a token file is given. A file that
// cannot be read is a CommandError (exit 2) naming the option.
std::shared_ptr<grpc::Channel> MakeChannel(const std::string& address, const GlobalOptions& global);

// grpc.health.v1 Check of the whole server (service ""): "SERVING", "NOT_SERVING", ...
// Returns the status of the call; `serving_status` is set when it succeeded.
grpc::Status CheckHealth(grpc::Channel& channel, std::chrono::milliseconds timeout,
                         std::string* serving_status);

// The services the server lists through grpc.reflection.v1alpha. Encoded by hand on a generic
// stub: the server already registers reflection.proto, and a second generated copy of it in one
// process aborts at start-up (docs/operations.md).
grpc::Status ListServices(grpc::Channel& channel, std::chrono::milliseconds timeout,
                          std::vector<std::string>* services);

}  // namespace wheelwear::client
