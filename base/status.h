// The one error type from sim/ up (LevelDB and Abseil style: no exceptions cross a layer): a
// code and a message that names the field or the file and the reason. The daemon maps it once
// to grpc::Status (server/status.h), the CLI once to its exit codes (client/cli.h).
#pragma once

#include <optional>
#include <string>
#include <utility>

namespace wheelwear {

class Status {
 public:
  enum class Code {
    kOk,
    kInvalidArgument,     // bad input: the message names the field and the reason
    kFailedPrecondition,  // valid input the physics cannot answer (e.g. no Hertz solution)
    kNotFound,
    kAlreadyExists,
    kCorruption,
    kIoError,
    kBusy,
    kReadOnly,
    kFull,
    kNewerSchema,
    kInternal
  };

  Status() = default;
  static Status Ok() { return {}; }
  static Status Error(Code code, std::string message) { return Status(code, std::move(message)); }
  static Status InvalidArgument(std::string message) {
    return Error(Code::kInvalidArgument, std::move(message));
  }
  static Status FailedPrecondition(std::string message) {
    return Error(Code::kFailedPrecondition, std::move(message));
  }
  // The validators' form (empty: valid; else "field: reason") as a status.
  static Status FromFieldError(const std::optional<std::string>& error) {
    return error ? InvalidArgument(*error) : Ok();
  }

  bool ok() const { return code_ == Code::kOk; }
  Code code() const { return code_; }
  const std::string& message() const { return message_; }
  std::string ToString() const { return ok() ? std::string("OK") : message_; }

 private:
  Status(Code code, std::string message) : code_(code), message_(std::move(message)) {}
  Code code_ = Code::kOk;
  std::string message_;
};

}  // namespace wheelwear
