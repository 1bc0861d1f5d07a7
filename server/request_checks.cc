#include "server/request_checks.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <random>

#include "api/jobspec.h"

namespace wheelwear::server {
namespace {

constexpr int kMaxLabels = 64;
constexpr size_t kMaxLabelKeyBytes = 128;
constexpr size_t kMaxLabelValueBytes = 1024;

}  // namespace

std::int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string NewId(const char* prefix) {
  static std::mutex mu;
  static std::mt19937_64 rng{std::random_device{}()};
  std::lock_guard lock(mu);
  char id[24];
  std::snprintf(id, sizeof id, "%s-%012llx", prefix,
                static_cast<unsigned long long>(rng() & 0xffffffffffffULL));
  return id;
}

bool HasControlCharacter(const std::string& text) {
  return std::any_of(text.begin(), text.end(),
                     [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; });
}

grpc::Status CheckLabels(const google::protobuf::Map<std::string, std::string>& labels, int added) {
  if (labels.size() + static_cast<size_t>(added) > static_cast<size_t>(kMaxLabels)) {
    return {grpc::StatusCode::INVALID_ARGUMENT,
            "labels: " + std::to_string(labels.size() + static_cast<size_t>(added)) +
                " labels, more than " + std::to_string(kMaxLabels)};
  }
  for (const auto& [key, value] : labels) {
    if (key.empty() || key.size() > kMaxLabelKeyBytes || HasControlCharacter(key)) {
      return {grpc::StatusCode::INVALID_ARGUMENT,
              "labels: a key must be 1 to " + std::to_string(kMaxLabelKeyBytes) +
                  " bytes without control characters (got one of " + std::to_string(key.size()) +
                  " bytes)"};
    }
    if (value.size() > kMaxLabelValueBytes || HasControlCharacter(value)) {
      return {grpc::StatusCode::INVALID_ARGUMENT, "labels[" + key + "]: a value must be at most " +
                                                      std::to_string(kMaxLabelValueBytes) +
                                                      " bytes without control characters (got " +
                                                      std::to_string(value.size()) + " bytes)"};
    }
  }
  return grpc::Status::OK;
}

void WithoutInlinePoints(v1::Job* job) {
  for (const api::MutableSpecProfile& p : api::SpecProfiles(job->mutable_spec())) {
    v1::ProfileRef* ref = p.ref;
    if (ref->has_inline_()) {
      ref->mutable_inline_()->clear_y_m();
      ref->mutable_inline_()->clear_z_m();
    }
  }
}

}  // namespace wheelwear::server
