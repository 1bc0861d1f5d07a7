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
    case Code::kReadOnly:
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
      code = grpc::StatusCode::RESOURCE_EXHAUSTED;
      break;
    case Code::kCorruption:
      code = grpc::StatusCode::DATA_LOSS;
      break;
    case Code::kIoError:
    case Code::kNewerSchema:
    case Code::kInternal:
      code = grpc::StatusCode::INTERNAL;
      break;
  }
  return {code, status.message()};
}

}  // namespace wheelwear::server
