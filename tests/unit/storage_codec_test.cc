// The compact stored forms of snapshots and histories (storage/codec.h) and the stores that use
// them, on real SQLite files. The reference throughout is the value written: every double must
// read back bit for bit.
#include <unistd.h>

#include <bit>
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sqlite3.h>

#include "storage/codec.h"
#include "storage/schema.h"
#include "storage/stores.h"

namespace wheelwear::storage {
namespace {

using ::testing::HasSubstr;

// Bitwise equality, so that -0.0, NaN payloads and the last ulp all count.
bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) return false;
  }
  return true;
}

template <typename Repeated>
std::vector<double> Vec(const Repeated& r) {
  return {r.begin(), r.end()};
}

// A wheel-like profile: y from -70 to 70 mm, z a tread and a flange, n points.
ProfilePoints NewProfile(int n) {
  ProfilePoints p;
  for (int i = 0; i < n; ++i) {
    const double y = -0.07 + 0.14 * i / (n - 1);
    p.y_m.push_back(y);
    p.z_m.push_back(0.05 * y + (y > 0.05 ? 30.0 * (y - 0.05) * (y - 0.05) : 0.0));
  }
  return p;
}

// One profile update: a smooth hollow of `depth_m` in a band around `centre_m`, as wear makes.
ProfilePoints Worn(const ProfilePoints& p, double centre_m, double depth_m) {
  ProfilePoints w = p;
  for (size_t i = 0; i < w.y_m.size(); ++i) {
    const double u = (w.y_m[i] - centre_m) / 0.015;
    if (std::abs(u) < 1) w.z_m[i] += depth_m * (1 - u * u) * (1 - u * u);
  }
  return w;
}

TEST(Codec, KeysAndDeltasReadBackBitForBit) {
  ProfilePoints p = NewProfile(1400);
  p.z_m[3] = -0.0;
  p.z_m[4] = std::numeric_limits<double>::denorm_min();
  p.z_m[5] = std::numeric_limits<double>::quiet_NaN();
  ProfilePoints back;
  const std::string key = EncodePoints(p, nullptr, {});
  ASSERT_TRUE(DecodePoints(SnapshotEncoding::kKey, key, nullptr, "key", &back).ok());
  EXPECT_TRUE(SameBits(back.y_m, p.y_m));
  EXPECT_TRUE(SameBits(back.z_m, p.z_m));

  const ProfilePoints worn = Worn(p, 0.005, 2e-7);
  const std::string delta = EncodePoints(worn, &p, {1, 0});
  SnapshotBase base;
  ASSERT_TRUE(DeltaBase(delta, &base).ok());
  EXPECT_EQ(base.wheel, 1u);
  EXPECT_EQ(base.sequence, 0u);
  ASSERT_TRUE(DecodePoints(SnapshotEncoding::kDelta, delta, &p, "delta", &back).ok());
  EXPECT_TRUE(SameBits(back.y_m, worn.y_m));
  EXPECT_TRUE(SameBits(back.z_m, worn.z_m));
  // The change confined to a band is what makes a delta small: a fifth of the key here.
  EXPECT_LT(delta.size(), key.size() / 5);
  EXPECT_LT(key.size(), 16 * p.y_m.size());
}

TEST(Codec, ADamagedBlobIsCorruptionNamingIt) {
  const ProfilePoints p = NewProfile(200);
  const std::string key = EncodePoints(p, nullptr, {});
  ProfilePoints back;
  for (const std::string& bad : {key.substr(0, 5), key.substr(0, key.size() - 3),
                                 std::string(key).replace(12, 4, "\xff\xff\xff\x7f")}) {
    const Status s = DecodePoints(SnapshotEncoding::kKey, bad, nullptr, "snapshot 3 of LF", &back);
    EXPECT_EQ(s.code(), Status::Code::kCorruption);
    EXPECT_THAT(s.message(), HasSubstr("snapshot 3 of LF"));
  }
  // A delta on a base of another point count.
  const std::string delta = EncodePoints(p, &p, {1, 0});
  const ProfilePoints other = NewProfile(199);
  EXPECT_EQ(DecodePoints(SnapshotEncoding::kDelta, delta, &other, "d", &back).code(),
            Status::Code::kCorruption);
}

TEST(Codec, HistoryEventsReadBackBitForBit) {
  v1::JobEvent e;
  e.set_seq(7);
  e.set_run_index(3);
  auto* h = e.mutable_history();
  for (const char* c : {"t_s", "y_front_m", "psi_front_rad"}) h->add_columns(c);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0, 1e-3);
  for (int r = 0; r < 500; ++r) {
    h->add_values(0.01 * r);
    h->add_values(n(rng));
    h->add_values(r == 7 ? -0.0 : n(rng));
  }
  EventEncoding encoding;
  const std::string blob = EncodeEvent(e, &encoding);
  EXPECT_EQ(encoding, EventEncoding::kHistory);
  v1::JobEvent back;
  ASSERT_TRUE(DecodeEvent(encoding, blob, "event 7", &back).ok());
  EXPECT_EQ(back.seq(), 7u);
  EXPECT_EQ(back.run_index(), 3u);
  EXPECT_EQ(back.history().columns_size(), 3);
  EXPECT_EQ(back.history().columns(2), "psi_front_rad");
  EXPECT_TRUE(SameBits(Vec(back.history().values()), Vec(h->values())));
  EXPECT_EQ(DecodeEvent(encoding, blob.substr(0, blob.size() / 2), "event 7", &back).code(),
            Status::Code::kCorruption);
  // Other events stay messages.
  v1::JobEvent progress;
  progress.mutable_progress()->set_fraction(0.5);
  EncodeEvent(progress, &encoding);
  EXPECT_EQ(encoding, EventEncoding::kMessage);
}

class SnapshotStores : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (std::filesystem::temp_directory_path() / "wheelwear-codec-XXXXXX").string();
    dir_ = mkdtemp(tmpl.data());
    Open();
    v1::Job job;
    job.set_job_id("j1");
    ASSERT_TRUE(JobStore(db_.get()).Create(job, 1, nullptr).ok());
  }
  void TearDown() override {
    db_.reset();
    std::filesystem::remove_all(dir_);
  }
  void Open() { ASSERT_TRUE(Database::Open(dir_ / Database::kFileName, &db_).ok()); }
  static v1::JobEvent SnapshotEvent(std::uint64_t seq, v1::Wheel wheel, std::uint32_t sequence,
                                    const ProfilePoints& p) {
    v1::JobEvent e;
    e.set_seq(seq);
    auto* s = e.mutable_snapshot();
    s->set_wheel(wheel);
    s->set_sequence(sequence);
    s->set_distance_m(10.0 * sequence);
    s->set_simulated_time_s(0.5 * sequence);
    s->set_wear_volume_m3(1e-9 * sequence);
    s->mutable_y_m()->Assign(p.y_m.begin(), p.y_m.end());
    s->mutable_z_m()->Assign(p.z_m.begin(), p.z_m.end());
    return e;
  }
  std::int64_t Count(const char* sql) {
    sqlite3_stmt* st = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db_->handle(), sql, -1, &st, nullptr), SQLITE_OK);
    EXPECT_EQ(sqlite3_step(st), SQLITE_ROW);
    const std::int64_t n = sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
    return n;
  }
  std::filesystem::path dir_;
  std::unique_ptr<Database> db_;
};

// Four wheels worn over more snapshots than a key interval, stored through the event log as a
// run stores them: each snapshot once, every one read back exactly by the history and by the
// events, from any starting point, and after reopening the file (no cache).
TEST_F(SnapshotStores, AWornRunReadsBackExactlyFromEveryPlace) {
  constexpr int kSequences = static_cast<int>(kKeyInterval) + 40;
  const v1::Wheel wheels[] = {v1::WHEEL_LF, v1::WHEEL_RF, v1::WHEEL_LR, v1::WHEEL_RR};
  std::map<std::pair<int, int>, ProfilePoints> written;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> centre(-0.03, 0.03);
  std::uint64_t seq = 0;
  std::int64_t stored = 0;
  for (int k = 0; k < kSequences; ++k) {
    std::vector<v1::JobEvent> batch;
    for (v1::Wheel w : wheels) {
      ProfilePoints p = k == 0 ? NewProfile(1400) : Worn(written[{w, k - 1}], centre(rng), 3e-7);
      batch.push_back(SnapshotEvent(++seq, w, static_cast<std::uint32_t>(k), p));
      written[{w, k}] = std::move(p);
    }
    ASSERT_TRUE(EventLog(db_.get()).Append("j1", batch).ok());
  }
  EXPECT_EQ(Count("SELECT count(*) FROM profile_snapshots"), 4 * kSequences);
  // Stored once: the events hold no points, and the whole is far below the points' own size.
  EXPECT_LT(Count("SELECT max(length(event)) FROM job_events"), 200);
  ASSERT_TRUE(JobStore(db_.get()).StoredBytes("j1", &stored).ok());
  EXPECT_EQ(stored, Count("SELECT sum(length(event)) FROM job_events") +
                        Count("SELECT sum(length(points)) FROM profile_snapshots"));
  EXPECT_LT(stored, 4 * kSequences * 16 * 1400 / 10);
  // Keys: each wheel's first at sequence 0 and kKeyInterval, all but one deltas of another's.
  EXPECT_EQ(Count("SELECT count(*) FROM profile_snapshots WHERE encoding = 1"), 2);

  for (int reopen = 0; reopen < 2; ++reopen) {
    for (v1::Wheel w : wheels) {
      std::vector<v1::ProfileSnapshot> history;
      ASSERT_TRUE(SnapshotStore(db_.get()).History("j1", w, 0, 0, &history).ok());
      ASSERT_EQ(history.size(), static_cast<size_t>(kSequences));
      for (const auto& s : history) {
        const ProfilePoints& p = written[{w, static_cast<int>(s.sequence())}];
        ASSERT_TRUE(SameBits(Vec(s.z_m()), p.z_m)) << w << " " << s.sequence();
        ASSERT_TRUE(SameBits(Vec(s.y_m()), p.y_m));
      }
      // A window starting past a key, as `history --min-distance` asks.
      history.clear();
      ASSERT_TRUE(
          SnapshotStore(db_.get()).History("j1", w, 10.0 * (kKeyInterval + 3), 0, &history).ok());
      ASSERT_EQ(history.size(), 37u);
      EXPECT_TRUE(SameBits(Vec(history[0].z_m()), written[{w, kKeyInterval + 3}].z_m));
    }
    // Every event from any place, with its points, and without when asked.
    for (std::uint64_t after : {std::uint64_t{0}, std::uint64_t{517}, seq - 3}) {
      std::vector<v1::JobEvent> events;
      ASSERT_TRUE(EventLog(db_.get()).ReadAfter("j1", after, 50, &events).ok());
      ASSERT_FALSE(events.empty());
      for (const auto& e : events) {
        const auto& s = e.snapshot();
        EXPECT_TRUE(SameBits(Vec(s.z_m()), written[{s.wheel(), s.sequence()}].z_m)) << e.seq();
        EXPECT_DOUBLE_EQ(s.distance_m(), 10.0 * s.sequence());
      }
      events.clear();
      ASSERT_TRUE(EventLog(db_.get()).ReadAfter("j1", after, 50, &events, false).ok());
      EXPECT_EQ(events[0].snapshot().z_m_size(), 0);
    }
    // A batch bounded by bytes (a watcher far behind holds that much, not `limit` profiles):
    // it stops at the first event that reaches the bound, and the next read goes on from there.
    std::vector<v1::JobEvent> bounded;
    ASSERT_TRUE(EventLog(db_.get()).ReadAfter("j1", 0, 500, &bounded, true, 100000).ok());
    size_t bytes = 0;
    for (size_t i = 0; i + 1 < bounded.size(); ++i) bytes += bounded[i].ByteSizeLong();
    EXPECT_LT(bytes, 100000u);
    EXPECT_GE(bytes + bounded.back().ByteSizeLong(), 100000u);
    EXPECT_EQ(bounded.size(), 100000 / (16 * 1400) + 1);  // 22.4 kB each
    db_.reset();
    Open();
  }
}

// A transaction rolled back after a snapshot leaves the connection's cache ahead of the file;
// the next snapshot must still be stored against what is stored, not what was cached.
TEST_F(SnapshotStores, ARolledBackSnapshotDoesNotSpoilTheNext) {
  const ProfilePoints p0 = NewProfile(600);
  const ProfilePoints lost = Worn(p0, 0.01, 5e-6);
  const ProfilePoints p1 = Worn(p0, -0.02, 4e-7);
  ASSERT_TRUE(EventLog(db_.get()).Append("j1", {SnapshotEvent(1, v1::WHEEL_LF, 0, p0)}).ok());
  const Status failed = db_->Transaction("rolled back", [&] {
    if (Status s = EventLog(db_.get()).Append("j1", {SnapshotEvent(2, v1::WHEEL_LF, 1, lost)});
        !s.ok()) {
      return s;
    }
    return Status::Error(Status::Code::kInternal, "made to fail");
  });
  ASSERT_FALSE(failed.ok());
  ASSERT_TRUE(EventLog(db_.get()).Append("j1", {SnapshotEvent(2, v1::WHEEL_LF, 1, p1)}).ok());
  ASSERT_TRUE(EventLog(db_.get()).Append("j1", {SnapshotEvent(3, v1::WHEEL_LF, 2, p1)}).ok());
  std::vector<v1::ProfileSnapshot> history;
  ASSERT_TRUE(SnapshotStore(db_.get()).History("j1", v1::WHEEL_LF, 0, 0, &history).ok());
  ASSERT_EQ(history.size(), 3u);
  EXPECT_TRUE(SameBits(Vec(history[1].z_m()), p1.z_m));
  EXPECT_TRUE(SameBits(Vec(history[2].z_m()), p1.z_m));
}

// A damaged file whose deltas refer to each other across wheels (LF's first to RF's, RF's to
// LF's) is corruption, named, not an endless decode.
TEST_F(SnapshotStores, DeltasThatReferToEachOtherAreCorruption) {
  const ProfilePoints p = NewProfile(50);
  for (const auto& [wheel, base] : {std::pair{"LF", 2u}, std::pair{"RF", 1u}}) {
    const std::string blob = EncodePoints(p, &p, {base, 0});
    sqlite3_stmt* st = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(db_->handle(),
                                 "INSERT INTO profile_snapshots VALUES ('j1', ?, 0, 0, 0, 0, 2, ?)",
                                 -1, &st, nullptr),
              SQLITE_OK);
    sqlite3_bind_text(st, 1, wheel, -1, SQLITE_STATIC);
    sqlite3_bind_blob(st, 2, blob.data(), static_cast<int>(blob.size()), SQLITE_TRANSIENT);
    ASSERT_EQ(sqlite3_step(st), SQLITE_DONE) << sqlite3_errmsg(db_->handle());
    sqlite3_finalize(st);
  }
  std::vector<v1::ProfileSnapshot> history;
  const Status s = SnapshotStore(db_.get()).History("j1", v1::WHEEL_LF, 0, 0, &history);
  EXPECT_EQ(s.code(), Status::Code::kCorruption);
  EXPECT_THAT(s.message(), HasSubstr("of wheel LF of j1"));
}

// A file of schema version 3, with a snapshot, its event and a history event stored whole as
// that version stored them, reads back the same after the migration, and grows compactly on.
TEST_F(SnapshotStores, RowsOfAnEarlierVersionReadBackAfterTheMigration) {
  db_.reset();
  const auto file = dir_ / "v3.db";
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &raw), SQLITE_OK);
  const auto migrations = Migrations();
  for (int v = 0; v < 3; ++v) {
    const std::string sql(migrations[static_cast<size_t>(v)]);
    ASSERT_EQ(sqlite3_exec(raw, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << v;
  }
  ASSERT_EQ(sqlite3_exec(raw,
                         "PRAGMA user_version = 3; INSERT INTO jobs (job_id, state, spec, "
                         "created_at_ms) VALUES ('old', 'SUCCEEDED', x'', 1)",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  const ProfilePoints p0 = NewProfile(300);
  const v1::JobEvent snapshot = SnapshotEvent(1, v1::WHEEL_RR, 0, p0);
  v1::JobEvent history;
  history.set_seq(2);
  history.mutable_history()->add_columns("t_s");
  history.mutable_history()->add_values(0.25);
  for (const auto& [sql, blob] :
       {std::pair{"INSERT INTO job_events VALUES ('old', 1, 'snapshot', ?)",
                  snapshot.SerializeAsString()},
        std::pair{"INSERT INTO job_events VALUES ('old', 2, 'history', ?)",
                  history.SerializeAsString()},
        std::pair{"INSERT INTO profile_snapshots VALUES ('old', 'RR', 0, 0, 0, 0, ?)",
                  snapshot.snapshot().SerializeAsString()}}) {
    sqlite3_stmt* st = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(raw, sql, -1, &st, nullptr), SQLITE_OK) << sql;
    sqlite3_bind_blob(st, 1, blob.data(), static_cast<int>(blob.size()), SQLITE_TRANSIENT);
    ASSERT_EQ(sqlite3_step(st), SQLITE_DONE) << sqlite3_errmsg(raw);
    sqlite3_finalize(st);
  }
  sqlite3_close(raw);

  ASSERT_TRUE(Database::Open(file, &db_).ok());
  std::vector<v1::JobEvent> events;
  ASSERT_TRUE(EventLog(db_.get()).ReadAfter("old", 0, 10, &events).ok());
  ASSERT_EQ(events.size(), 2u);
  EXPECT_TRUE(SameBits(Vec(events[0].snapshot().z_m()), p0.z_m));
  EXPECT_EQ(events[1].history().values(0), 0.25);
  // A snapshot stored now is the change against the old row.
  const ProfilePoints p1 = Worn(p0, 0.0, 1e-6);
  ASSERT_TRUE(EventLog(db_.get()).Append("old", {SnapshotEvent(3, v1::WHEEL_RR, 1, p1)}).ok());
  std::vector<v1::ProfileSnapshot> back;
  ASSERT_TRUE(SnapshotStore(db_.get()).History("old", v1::WHEEL_RR, 0, 0, &back).ok());
  ASSERT_EQ(back.size(), 2u);
  EXPECT_TRUE(SameBits(Vec(back[0].z_m()), p0.z_m));
  EXPECT_TRUE(SameBits(Vec(back[1].z_m()), p1.z_m));
  EXPECT_EQ(Count("SELECT encoding FROM profile_snapshots WHERE sequence = 1"), 2);
}

}  // namespace
}  // namespace wheelwear::storage
