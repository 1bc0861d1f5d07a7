// Compact, exact encodings of what a wear job stores most of (docs/operations.md, "Storage").
//
// Doubles are stored as their bit patterns, byte-shuffled (the k-th bytes of all words together,
// so shared exponents and zeros form runs) and deflated. A wear run changes a profile only
// within its contact band, so each profile snapshot is stored as the change against an earlier
// one: the XOR of the bit patterns, zero where a point did not move. A time history's values are
// packed column by column, where neighbouring words share their high bytes. Every value reads
// back bit for bit.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "base/status.h"
#include "wheelwear/v1/job.pb.h"

namespace wheelwear::storage {

// --- profile snapshots ---

struct ProfilePoints {
  std::vector<double> y_m;
  std::vector<double> z_m;
  bool operator==(const ProfilePoints&) const = default;
};

// How a row of profile_snapshots holds its points (column `encoding`).
enum class SnapshotEncoding : int {
  kMessage = 0,  // a serialized wheelwear.v1.ProfileSnapshot (schema versions 1 to 3)
  kKey = 1,      // the points alone
  kDelta = 2,    // the change against another row (its base)
};

// Every kKeyInterval-th sequence of a wheel is a key, or the change against another wheel's key
// of the same sequence (the four wheels of a job start from the same profile), so a read decodes
// at most kKeyInterval deltas.
inline constexpr std::uint32_t kKeyInterval = 256;

// A delta's base: a row of the same job. `wheel` is a wheelwear.v1.Wheel value.
struct SnapshotBase {
  std::uint32_t wheel = 0;
  std::uint32_t sequence = 0;
};

// The encoded points (y and z of equal length): against `base` (kDelta, the same point count;
// `base_row` is recorded) or alone (base null: kKey).
std::string EncodePoints(const ProfilePoints& points, const ProfilePoints* base,
                         SnapshotBase base_row);

// A delta's base (kCorruption for a blob too short to hold one).
Status DeltaBase(std::string_view blob, SnapshotBase* base);

// Decodes `blob` of `encoding` kKey or kDelta (`base`: the decoded base of a delta). kCorruption,
// naming `what`, when the blob does not decode or does not fit its base.
Status DecodePoints(SnapshotEncoding encoding, std::string_view blob, const ProfilePoints* base,
                    const std::string& what, ProfilePoints* out);

// The last snapshot stored of each (job, wheel) on one connection, so that the next is stored as
// its change without decoding the rows before it. An entry is used only while it matches the
// stored row: a transaction rolled back leaves it stale, never wrong.
class SnapshotCache {
 public:
  struct Entry {
    std::int64_t sequence = -1;
    std::string blob;
    ProfilePoints points;
  };
  const Entry* Find(const std::string& job_id, const std::string& wheel) const {
    const auto it = entries_.find({job_id, wheel});
    return it == entries_.end() ? nullptr : &it->second;
  }
  void Set(const std::string& job_id, const std::string& wheel, Entry entry) {
    if (entries_.size() >= kMaxEntries) entries_.clear();  // a few MB at most
    entries_[{job_id, wheel}] = std::move(entry);
  }

 private:
  static constexpr size_t kMaxEntries = 256;
  std::map<std::pair<std::string, std::string>, Entry> entries_;
};

// --- job events ---

// How a row of job_events holds its event (column `encoding`).
enum class EventEncoding : int {
  kMessage = 0,  // a serialized wheelwear.v1.JobEvent
  kHistory = 1,  // a history event: the message without its values, then the values packed
};

// The stored form of `event`, and its encoding.
std::string EncodeEvent(const wheelwear::v1::JobEvent& event, EventEncoding* encoding);
Status DecodeEvent(EventEncoding encoding, std::string_view blob, const std::string& what,
                   wheelwear::v1::JobEvent* out);

}  // namespace wheelwear::storage
