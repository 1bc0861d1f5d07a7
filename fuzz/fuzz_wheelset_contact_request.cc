// EvaluateWheelsetContact on a request as it comes off the wire (binary protobuf): validation,
// then the evaluation itself for whatever passes it (built-in and inline profiles).
#include <google/protobuf/stubs/logging.h>

#include "api/wheelset_contact.h"
#include "fuzz/fuzz.h"
#include "wheelwear/v1/contact.pb.h"

WHEELWEAR_FUZZ_QUIET_PROTOBUF;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace wheelwear;
  v1::EvaluateWheelsetContactRequest request;
  if (!request.ParseFromArray(data, static_cast<int>(size))) return 0;
  v1::EvaluateWheelsetContactResponse response;
  const Status s = api::EvaluateWheelsetContact(request, api::BuiltinProfiles(), &response);
  if (!s.ok()) fuzz::ExpectMessage(s.message(), "EvaluateWheelsetContact");
  return 0;
}
