// What every fuzz target shares: the bytes as text, and a check that an error, when the code
// under test returns one, is a readable line naming what is wrong (issue 22: "the field named").
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <google/protobuf/util/json_util.h>

namespace wheelwear::fuzz {

// Protobuf logs every string that is not UTF-8 as it parses: noise, thousands of times a second.
#define WHEELWEAR_FUZZ_QUIET_PROTOBUF                      \
  [[maybe_unused]] static const bool quiet_protobuf = [] { \
    google::protobuf::SetLogHandler(nullptr);              \
    return true;                                           \
  }()

inline std::string Text(const std::uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// The JSON of a message as the case, route and sweep files are read: unknown fields refused.
inline bool ParseJson(const std::string& text, google::protobuf::Message* message) {
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  return google::protobuf::util::JsonStringToMessage(text, message, options).ok();
}

// A refusal must say something: an empty error message is a bug as much as a crash is.
inline void ExpectMessage(const std::string& error, const char* where) {
  if (error.empty()) {
    std::fprintf(stderr, "%s: an input was refused with an empty message\n", where);
    std::abort();
  }
}

}  // namespace wheelwear::fuzz
