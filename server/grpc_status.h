// The one mapping of the error type (base/status.h) to gRPC's status codes: bad input
// INVALID_ARGUMENT, a busy or full database UNAVAILABLE (try again), a storage fault INTERNAL.
#pragma once

#include <grpcpp/support/status.h>

#include "base/status.h"

namespace wheelwear::server {

grpc::Status ToGrpcStatus(const wheelwear::Status& status);

}  // namespace wheelwear::server
