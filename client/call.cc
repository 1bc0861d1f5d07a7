#include "client/call.h"

#include "client/connection.h"
#include "sim/vehicle/half_car.h"

namespace wheelwear::client {

namespace v1 = wheelwear::v1;

Call Connect(const GlobalOptions& global) {
  Call c;
  c.address = ResolveServerAddress(global.server);
  c.timeout = std::chrono::milliseconds(static_cast<long>(global.timeout_s * 1000.0));
  c.stub = v1::Wheelwear::NewStub(MakeChannel(c.address, global));
  return c;
}

void Call::Fail(const grpc::Status& status) const {
  switch (status.error_code()) {
    case grpc::StatusCode::INVALID_ARGUMENT:
    case grpc::StatusCode::NOT_FOUND:
    case grpc::StatusCode::FAILED_PRECONDITION:
      throw CommandError{kExitUsage, status.error_message()};
    default:
      throw CommandError{kExitUnreachable, "server " + address + " unreachable or refused: " +
                                               status.error_message()};
  }
}

std::string StateName(v1::JobState state) {
  std::string n = v1::JobState_Name(state);
  const std::string prefix = "JOB_STATE_";
  return n.rfind(prefix, 0) == 0 ? n.substr(prefix.size()) : n;
}

// The API numbers wheels from 1 in the simulation's order (LF, RF, LR, RR).
const char* WheelName(v1::Wheel w) {
  return w >= v1::WHEEL_LF && w <= v1::WHEEL_RR ? vehicle::WheelName(static_cast<int>(w) - 1) : "?";
}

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
