// A sweep (docs/cases.md, "Sweeps") as SubmitSweep takes it: the JSON of a SubmitSweepRequest
// whose base is a case, expanded into its combinations, each validated as a case.
#include <google/protobuf/stubs/logging.h>

#include "api/jobspec.h"
#include "fuzz/fuzz.h"
#include "server/sweep_expansion.h"

WHEELWEAR_FUZZ_QUIET_PROTOBUF;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace wheelwear;
  v1::SubmitSweepRequest request;
  if (!fuzz::ParseJson(fuzz::Text(data, size), &request)) return 0;
  const server::SpecCheck check = [](const v1::JobSpec& spec, const std::string& field) {
    simulation::Case c;
    if (auto error = api::ToCase(spec, api::BuiltinProfiles(), &c)) {
      return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, field + *error);
    }
    return grpc::Status::OK;
  };
  std::vector<v1::Job> jobs;
  // A small limit: the expansion's cost is its combinations', and the limit's check is the
  // daemon's own.
  if (const grpc::Status s = server::ExpandSweep(request, 16, "s-fuzz", check, &jobs); !s.ok()) {
    fuzz::ExpectMessage(s.error_message(), "ExpandSweep");
  }
  return 0;
}
