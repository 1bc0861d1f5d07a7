// A measured track (docs/cases.md, "Measured track"): the CSV a track recording car writes.
#include "fuzz/fuzz.h"
#include "sim/track/alignment.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace wheelwear;
  track::MeasuredTrack out;
  if (auto error = track::ParseMeasuredTrackCsv(fuzz::Text(data, size), &out)) {
    fuzz::ExpectMessage(*error, "ParseMeasuredTrackCsv");
  }
  return 0;
}
