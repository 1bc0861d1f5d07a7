// Checks of requests beyond the validity of a spec (api/ checks that), and the small
// helpers the lifecycle's files share: ids, time, what listings leave out.
#pragma once

#include <cstdint>
#include <string>

#include <google/protobuf/map.h>
#include <grpcpp/support/status.h>

#include "wheelwear/v1/job.pb.h"

namespace wheelwear::server {

// Labels are for finding jobs, not for carrying data: at most 64 (`added` of them the daemon's
// own), keys of 1-128 bytes, values of at most 1 KiB, no control characters. INVALID_ARGUMENT
// naming the label otherwise.
grpc::Status CheckLabels(const google::protobuf::Map<std::string, std::string>& labels, int added);

// Profile names: at most this many bytes, without control characters (a newline would break
// `profiles list`).
inline constexpr size_t kMaxProfileNameBytes = 128;
bool HasControlCharacter(const std::string& text);

// A job as listings show it: its spec's inline profiles without their points (GetJob has them).
void WithoutInlinePoints(v1::Job* job);

// "j-0123456789ab": the prefix and 48 random bits in hex.
std::string NewId(const char* prefix);
std::int64_t NowMs();  // wall-clock time, for stored timestamps

}  // namespace wheelwear::server
