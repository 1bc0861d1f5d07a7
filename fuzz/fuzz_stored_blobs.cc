// The stored forms of storage/codec.h, as a damaged database might hold them: decoding any
// bytes gives a decoded value or kCorruption, never a crash.
#include <google/protobuf/stubs/logging.h>

#include "fuzz/fuzz.h"
#include "storage/codec.h"

WHEELWEAR_FUZZ_QUIET_PROTOBUF;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace wheelwear;
  const std::string blob = fuzz::Text(data, size);
  storage::ProfilePoints base{{0.0, 1.0, 2.0}, {0.0, -1.0, 0.5}};
  storage::ProfilePoints out;
  for (auto e : {storage::SnapshotEncoding::kKey, storage::SnapshotEncoding::kDelta}) {
    const wheelwear::Status s = storage::DecodePoints(e, blob, &base, "fuzz", &out);
    if (!s.ok()) fuzz::ExpectMessage(s.message(), "DecodePoints");
  }
  v1::JobEvent event;
  const wheelwear::Status s =
      storage::DecodeEvent(storage::EventEncoding::kHistory, blob, "fuzz", &event);
  if (!s.ok()) fuzz::ExpectMessage(s.message(), "DecodeEvent");
  return 0;
}
