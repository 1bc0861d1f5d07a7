// A route file (docs/cases.md, "Routes") as a case names it: the JSON of a Route, read as
// InlineCaseFiles reads it, then validated and built as part of a tangent-track case.
#include <google/protobuf/stubs/logging.h>

#include "api/jobspec.h"
#include "fuzz/fuzz.h"

WHEELWEAR_FUZZ_QUIET_PROTOBUF;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace wheelwear;
  v1::Route route;
  if (!fuzz::ParseJson(fuzz::Text(data, size), &route)) return 0;
  v1::JobSpec spec;
  spec.mutable_wheel_profile()->set_name("aar-1in20");
  spec.mutable_rail_profile()->set_name("rail-132re");
  spec.set_dynamics_only(true);
  *spec.mutable_route() = route;
  simulation::Case c;
  if (auto error = api::ToCase(spec, api::BuiltinProfiles(), &c)) {
    fuzz::ExpectMessage(*error, "ToCase");
  }
  return 0;
}
