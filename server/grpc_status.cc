#include "server/grpc_status.h"

namespace wheelwear::server {

grpc::Status ToGrpcStatus(const wheelwear::Status& status) {
  using Code = wheelwear::Status::Code;
  auto code = grpc::StatusCode::INTERNAL;
  switch (status.code()) {
    case Code::kOk:
      return grpc::Status::OK;
    case Code::kInvalidArgument:
      code = grpc::StatusCode::INVALID_ARGUMENT;
      break;
    case Code::kFailedPrecondition:
      code = grpc::StatusCode::FAILED_PRECONDITION;
      break;
    case Code::kNotFound:
      code = grpc::StatusCode::NOT_FOUND;
      break;
    case Code::kAlreadyExists:
      code = grpc::StatusCode::ALREADY_EXISTS;
      break;
    case Code::kBusy:
      code = grpc::StatusCode::UNAVAILABLE;
      break;
    case Code::kFull:
      // Transient for the caller: it holds on and tries again once space is freed.
      return {grpc::StatusCode::UNAVAILABLE, "storage full (try again later): " + status.message()};
    case Code::kCorruption:
    case Code::kReadOnly:
    case Code::kIoError:
    case Code::kNewerSchema:
    case Code::kInternal:
      code = grpc::StatusCode::INTERNAL;
      break;
  }
  return {code, status.message()};
}

}  // namespace wheelwear::server
