#include "client/call.h"

#include "client/connection.h"

namespace wheelwear::client {

namespace v1 = wheelwear::v1;

Call Connect(const GlobalOptions& global) {
  Call c;
  c.address = ResolveServerAddress(global.server);
  c.timeout = std::chrono::milliseconds(static_cast<long>(global.timeout_s * 1000.0));
  c.stub = v1::Wheelwear::NewStub(MakeChannel(c.address, global));
  return c;
}

CommandError CallError(const std::string& address, const grpc::Status& status) {
  const std::string& why = status.error_message();
  const std::string server = "server " + address;
  switch (status.error_code()) {
    case grpc::StatusCode::INVALID_ARGUMENT:
    case grpc::StatusCode::NOT_FOUND:
    case grpc::StatusCode::FAILED_PRECONDITION:
    case grpc::StatusCode::ALREADY_EXISTS:
    case grpc::StatusCode::OUT_OF_RANGE:
      return {kExitUsage, why};
    case grpc::StatusCode::UNAVAILABLE:
      return {kExitUnreachable, server + " unreachable: " + why};
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return {kExitUnreachable, server + " did not answer in time (--timeout): " + why};
    case grpc::StatusCode::UNAUTHENTICATED:
    case grpc::StatusCode::PERMISSION_DENIED:
      return {kExitUnreachable, server + " refused the call: " + why};
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return {kExitUnreachable, server + " is at a limit: " + why};
    default:
      return {kExitUnreachable, server + " failed the call (" +
                                    std::string(StatusCodeName(status.error_code())) + "): " + why};
  }
}

const char* StatusCodeName(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK:
      return "OK";
    case grpc::StatusCode::CANCELLED:
      return "CANCELLED";
    case grpc::StatusCode::UNKNOWN:
      return "UNKNOWN";
    case grpc::StatusCode::INVALID_ARGUMENT:
      return "INVALID_ARGUMENT";
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return "DEADLINE_EXCEEDED";
    case grpc::StatusCode::NOT_FOUND:
      return "NOT_FOUND";
    case grpc::StatusCode::ALREADY_EXISTS:
      return "ALREADY_EXISTS";
    case grpc::StatusCode::PERMISSION_DENIED:
      return "PERMISSION_DENIED";
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return "RESOURCE_EXHAUSTED";
    case grpc::StatusCode::FAILED_PRECONDITION:
      return "FAILED_PRECONDITION";
    case grpc::StatusCode::ABORTED:
      return "ABORTED";
    case grpc::StatusCode::OUT_OF_RANGE:
      return "OUT_OF_RANGE";
    case grpc::StatusCode::UNIMPLEMENTED:
      return "UNIMPLEMENTED";
    case grpc::StatusCode::INTERNAL:
      return "INTERNAL";
    case grpc::StatusCode::UNAVAILABLE:
      return "UNAVAILABLE";
    case grpc::StatusCode::DATA_LOSS:
      return "DATA_LOSS";
    case grpc::StatusCode::UNAUTHENTICATED:
      return "UNAUTHENTICATED";
    default:
      return "an unknown code";
  }
}

void Call::Fail(const grpc::Status& status) const { throw CallError(address, status); }

void AddLabels(const std::vector<std::string>& labels,
               google::protobuf::Map<std::string, std::string>* out) {
  for (const auto& l : labels) {
    const auto eq = l.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw CommandError{kExitUsage, "--label: expected key=value (got \"" + l + "\")"};
    }
    (*out)[l.substr(0, eq)] = l.substr(eq + 1);
  }
}

}  // namespace wheelwear::client
