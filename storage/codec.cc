#include "storage/codec.h"

#include <zlib.h>

#include <bit>

namespace wheelwear::storage {
namespace {

constexpr std::uint32_t kMaxWords = 1u << 26;

// Integers are little-endian in every blob.
void PutU32(std::uint32_t v, std::string* out) {
  for (int k = 0; k < 4; ++k) out->push_back(static_cast<char>((v >> (8 * k)) & 0xff));
}
std::uint32_t GetU32(std::string_view in, size_t at) {
  std::uint32_t v = 0;
  for (size_t k = 0; k < 4; ++k) {
    v |= static_cast<std::uint32_t>(static_cast<unsigned char>(in[at + k])) << (8 * k);
  }
  return v;
}

Status Corrupt(const std::string& what, const std::string& why) {
  return Status::Error(Status::Code::kCorruption, "stored " + what + " does not decode: " + why);
}

// [u32 word count n][u32 nonzero words m][deflated: a bitmap of the nonzero words (bit j of
// byte j / 8 for word j), then byte k of the i-th nonzero word at k * m + i], appended to `out`.
// The zero words (the points a profile update did not move) cost a bit each, so the inflate
// that a read pays for is proportional to the change, not to the profile.
void PackWords(const std::vector<std::uint64_t>& w, std::string* out) {
  const size_t n = w.size();
  const size_t bitmap_bytes = (n + 7) / 8;
  size_t m = 0;
  for (std::uint64_t x : w) m += x != 0 ? 1 : 0;
  std::string raw(bitmap_bytes + 8 * m, '\0');
  size_t i = 0;
  for (size_t j = 0; j < n; ++j) {
    if (w[j] == 0) continue;
    raw[j / 8] = static_cast<char>(raw[j / 8] | (1 << (j % 8)));
    for (size_t k = 0; k < 8; ++k) {
      raw[bitmap_bytes + k * m + i] = static_cast<char>((w[j] >> (8 * k)) & 0xff);
    }
    ++i;
  }
  PutU32(static_cast<std::uint32_t>(n), out);
  PutU32(static_cast<std::uint32_t>(m), out);
  const size_t at = out->size();
  uLongf packed = compressBound(static_cast<uLong>(raw.size()));
  out->resize(at + packed);
  // Level 6 (zlib's default): 6 % smaller than level 1 on the snapshots' changes
  // (bench/storage_bench).
  compress2(reinterpret_cast<Bytef*>(out->data() + at), &packed,
            reinterpret_cast<const Bytef*>(raw.data()), static_cast<uLong>(raw.size()), 6);
  out->resize(at + packed);
}

Status UnpackWords(std::string_view blob, const std::string& what, std::vector<std::uint64_t>* w) {
  if (blob.size() < 8) return Corrupt(what, "shorter than its word counts");
  const std::uint32_t n = GetU32(blob, 0);
  const std::uint32_t m = GetU32(blob, 4);
  if (n > kMaxWords || m > n) {
    return Corrupt(what, "word counts of " + std::to_string(n) + " and " + std::to_string(m));
  }
  const size_t bitmap_bytes = (static_cast<size_t>(n) + 7) / 8;
  // Deflate packs at most 1032 bytes into one: larger counts are damage, refused before the
  // buffer they would need is allocated.
  if (bitmap_bytes + 8 * static_cast<size_t>(m) > 1032 * (blob.size() - 8) + 64) {
    return Corrupt(what, "word counts its bytes cannot hold");
  }
  thread_local std::string raw;  // reused: a history read decodes hundreds in a row
  raw.resize(bitmap_bytes + 8 * static_cast<size_t>(m));
  uLongf bytes = static_cast<uLongf>(raw.size());
  const int rc = uncompress(reinterpret_cast<Bytef*>(raw.data()), &bytes,
                            reinterpret_cast<const Bytef*>(blob.data() + 8),
                            static_cast<uLong>(blob.size() - 8));
  if (rc != Z_OK || bytes != raw.size()) return Corrupt(what, "its words do not inflate");
  const auto* bitmap = reinterpret_cast<const unsigned char*>(raw.data());
  const auto* words = bitmap + bitmap_bytes;
  w->assign(n, 0);
  size_t i = 0;
  for (size_t j = 0; j < n; ++j) {
    if ((bitmap[j / 8] & (1u << (j % 8))) == 0) continue;
    if (i == m) return Corrupt(what, "more words marked than stored");
    std::uint64_t x = 0;
    for (size_t k = 0; k < 8; ++k) x |= static_cast<std::uint64_t>(words[k * m + i]) << (8 * k);
    (*w)[j] = x;
    ++i;
  }
  if (i != m) return Corrupt(what, "fewer words marked than stored");
  return Status::Ok();
}

std::vector<std::uint64_t> Words(const ProfilePoints& p) {
  std::vector<std::uint64_t> w;
  w.reserve(p.y_m.size() + p.z_m.size());
  for (double y : p.y_m) w.push_back(std::bit_cast<std::uint64_t>(y));
  for (double z : p.z_m) w.push_back(std::bit_cast<std::uint64_t>(z));
  return w;
}

// A snapshot's blob: [u32 base wheel][u32 base sequence][packed words: y then z]; a key's base
// is 0, 0.
constexpr size_t kSnapshotHeaderBytes = 8;

}  // namespace

std::string EncodePoints(const ProfilePoints& points, const ProfilePoints* base,
                         SnapshotBase base_row) {
  std::vector<std::uint64_t> w = Words(points);
  if (base != nullptr) {
    const std::vector<std::uint64_t> b = Words(*base);
    for (size_t i = 0; i < w.size() && i < b.size(); ++i) w[i] ^= b[i];
  } else {
    base_row = {};
  }
  std::string out;
  PutU32(base_row.wheel, &out);
  PutU32(base_row.sequence, &out);
  PackWords(w, &out);
  return out;
}

Status DeltaBase(std::string_view blob, SnapshotBase* base) {
  if (blob.size() < kSnapshotHeaderBytes) return Corrupt("snapshot", "shorter than its header");
  *base = {GetU32(blob, 0), GetU32(blob, 4)};
  return Status::Ok();
}

Status DecodePoints(SnapshotEncoding encoding, std::string_view blob, const ProfilePoints* base,
                    const std::string& what, ProfilePoints* out) {
  if (blob.size() < kSnapshotHeaderBytes) return Corrupt(what, "shorter than its header");
  thread_local std::vector<std::uint64_t> w;
  if (Status s = UnpackWords(blob.substr(kSnapshotHeaderBytes), what, &w); !s.ok()) return s;
  if (w.size() % 2 != 0) return Corrupt(what, "an odd word count");
  const size_t n = w.size() / 2;
  const bool delta = encoding == SnapshotEncoding::kDelta;
  if (delta && (base == nullptr || base->y_m.size() != n || base->z_m.size() != n)) {
    return Corrupt(what, "its base has another point count");
  }
  out->y_m.resize(n);
  out->z_m.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const std::uint64_t by = delta ? std::bit_cast<std::uint64_t>(base->y_m[i]) : 0;
    const std::uint64_t bz = delta ? std::bit_cast<std::uint64_t>(base->z_m[i]) : 0;
    out->y_m[i] = std::bit_cast<double>(w[i] ^ by);
    out->z_m[i] = std::bit_cast<double>(w[n + i] ^ bz);
  }
  return Status::Ok();
}

// A history event's blob: [u32 message bytes][the event without its values][packed words,
// column-major].
std::string EncodeEvent(const wheelwear::v1::JobEvent& event, EventEncoding* encoding) {
  const auto& h = event.history();
  const size_t columns = static_cast<size_t>(h.columns_size());
  if (!event.has_history() || columns == 0 || static_cast<size_t>(h.values_size()) % columns != 0) {
    *encoding = EventEncoding::kMessage;
    return event.SerializeAsString();
  }
  *encoding = EventEncoding::kHistory;
  wheelwear::v1::JobEvent head = event;
  head.mutable_history()->clear_values();
  const std::string message = head.SerializeAsString();
  const size_t rows = static_cast<size_t>(h.values_size()) / columns;
  std::vector<std::uint64_t> w;
  w.reserve(static_cast<size_t>(h.values_size()));
  for (size_t c = 0; c < columns; ++c) {
    for (size_t r = 0; r < rows; ++r) {
      w.push_back(std::bit_cast<std::uint64_t>(h.values(static_cast<int>(r * columns + c))));
    }
  }
  std::string out;
  PutU32(static_cast<std::uint32_t>(message.size()), &out);
  out += message;
  PackWords(w, &out);
  return out;
}

Status DecodeEvent(EventEncoding encoding, std::string_view blob, const std::string& what,
                   wheelwear::v1::JobEvent* out) {
  if (encoding == EventEncoding::kMessage) {
    if (!out->ParseFromArray(blob.data(), static_cast<int>(blob.size()))) {
      return Status::Error(Status::Code::kCorruption, "stored " + what + " does not parse");
    }
    return Status::Ok();
  }
  if (encoding != EventEncoding::kHistory) {
    return Corrupt(what, "encoding " + std::to_string(static_cast<int>(encoding)));
  }
  if (blob.size() < 4) return Corrupt(what, "shorter than its header");
  const std::uint32_t message_bytes = GetU32(blob, 0);
  if (message_bytes > blob.size() - 4) return Corrupt(what, "a message longer than the blob");
  if (!out->ParseFromArray(blob.data() + 4, static_cast<int>(message_bytes))) {
    return Corrupt(what, "its message does not parse");
  }
  std::vector<std::uint64_t> w;
  if (Status s = UnpackWords(blob.substr(4 + message_bytes), what, &w); !s.ok()) return s;
  const size_t columns = static_cast<size_t>(out->history().columns_size());
  if (columns == 0 || w.size() % columns != 0) return Corrupt(what, "values that fit no row");
  const size_t rows = w.size() / columns;
  auto* values = out->mutable_history()->mutable_values();
  values->Resize(static_cast<int>(w.size()), 0.0);
  for (size_t c = 0; c < columns; ++c) {
    for (size_t r = 0; r < rows; ++r) {
      values->Set(static_cast<int>(r * columns + c), std::bit_cast<double>(w[c * rows + r]));
    }
  }
  return Status::Ok();
}

}  // namespace wheelwear::storage
