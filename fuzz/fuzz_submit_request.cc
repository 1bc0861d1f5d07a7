// The validation behind SubmitJob, on a SubmitJobRequest as it comes off the wire (binary
// protobuf): its labels, then its spec converted to a case (the daemon's order).
#include <google/protobuf/stubs/logging.h>

#include "api/jobspec.h"
#include "fuzz/fuzz.h"
#include "server/request_checks.h"
#include "wheelwear/v1/service.pb.h"

WHEELWEAR_FUZZ_QUIET_PROTOBUF;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace wheelwear;
  v1::SubmitJobRequest request;
  if (!request.ParseFromArray(data, static_cast<int>(size))) return 0;
  if (const grpc::Status s = server::CheckLabels(request.labels(), 0); !s.ok()) {
    fuzz::ExpectMessage(s.error_message(), "CheckLabels");
    return 0;
  }
  simulation::Case c;
  if (auto error = api::ToCase(request.spec(), api::BuiltinProfiles(), &c)) {
    fuzz::ExpectMessage(*error, "ToCase");
  }
  return 0;
}
