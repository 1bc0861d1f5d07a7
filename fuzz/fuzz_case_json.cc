// A case file (docs/cases.md) as `wheelwear run` and `submit` read it: the JSON of a JobSpec,
// then its validation and conversion to a simulation case with the built-in profiles.
#include <google/protobuf/stubs/logging.h>

#include "api/jobspec.h"
#include "fuzz/fuzz.h"

WHEELWEAR_FUZZ_QUIET_PROTOBUF;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace wheelwear;
  v1::JobSpec spec;
  if (auto error = api::ParseCaseJson(fuzz::Text(data, size), &spec)) {
    fuzz::ExpectMessage(*error, "ParseCaseJson");
    return 0;
  }
  simulation::Case c;
  if (auto error = api::ToCase(spec, api::BuiltinProfiles(), &c)) {
    fuzz::ExpectMessage(*error, "ToCase");
  }
  return 0;
}
