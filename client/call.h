// The daemon as the commands call it: a stub with the CLI's --timeout on every unary call, and
// the one mapping of call failures to exit codes (docs/cli.md). Shared by the job, profile and
// sweep commands.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <google/protobuf/map.h>
#include <grpcpp/grpcpp.h>

#include "client/cli.h"
#include "client/connection.h"
#include "wheelwear/v1/names.h"
#include "wheelwear/v1/service.grpc.pb.h"

namespace wheelwear::client {

template <class Request, class Response>
using UnaryMethod = grpc::Status (wheelwear::v1::Wheelwear::Stub::*)(grpc::ClientContext*,
                                                                     const Request&, Response*);

struct Call {
  std::string address;
  std::chrono::milliseconds timeout;
  std::unique_ptr<wheelwear::v1::Wheelwear::Stub> stub;

  template <class Request, class Response>
  grpc::Status Try(UnaryMethod<Request, Response> method, const Request& request,
                   Response* response) const {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + timeout);
    return (stub.get()->*method)(&context, request, response);
  }

  // The same; a failure ends the command (see Fail).
  template <class Request, class Response>
  Response Unary(UnaryMethod<Request, Response> method, const Request& request) const {
    Response response;
    if (grpc::Status s = Try(method, request, &response); !s.ok()) Fail(s);
    return response;
  }

  // Throws CallError(address, status).
  [[noreturn]] void Fail(const grpc::Status& status) const;
};

// The one mapping of a failed call to the CLI's exit code and line (docs/cli.md): the user's
// input (INVALID_ARGUMENT, NOT_FOUND, FAILED_PRECONDITION, ALREADY_EXISTS, OUT_OF_RANGE) exits 2
// with the server's message; the rest exits 3, each code in its own words (unreachable, no
// answer in time, refused, at a limit, or the code's name).
CommandError CallError(const std::string& address, const grpc::Status& status);

// "RESOURCE_EXHAUSTED" for grpc::StatusCode::RESOURCE_EXHAUSTED.
const char* StatusCodeName(grpc::StatusCode code);

Call Connect(const GlobalOptions& global);

// `request` answered by the daemon's `method` when one is named (--server or $WHEELWEAR_SERVER),
// else by `local` (the same api/ function the daemon calls) in process: one answer either way.
template <class Request, class Response, class Local>
Response CallOrLocal(const GlobalOptions& global, UnaryMethod<Request, Response> method,
                     const Request& request, const Local& local) {
  if (DaemonNamed(global.server)) {
    return Connect(global).Unary(method, request);
  }
  Response response;
  ThrowUnlessOk(local(request, &response));
  return response;
}

// --label key=value options into a label map (CommandError on a malformed one).
void AddLabels(const std::vector<std::string>& labels,
               google::protobuf::Map<std::string, std::string>* out);

}  // namespace wheelwear::client
