// What a wear job stores per simulated second (issue 22, item 7: at most 1/10 of the bytes of
// schema version 3, every profile read back exactly). One real case, the 45 mph AAR empty tread
// preset (10 s, every profile update), run once through the daemon's api::RunJob; its events are
// stored two ways in the same run:
//   - v3, the baseline: as the build before schema version 4 stored them, each event whole in
//     job_events and each snapshot whole again in profile_snapshots;
//   - now: through EventLog, in batches as the event writer commits them.
// Each figure is the growth of the database file (after a WAL checkpoint) over the empty file's,
// per simulated second. The stored events are then read back and compared bit for bit.
#include <unistd.h>

#include <bit>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <benchmark/benchmark.h>
#include <sqlite3.h>

#include "api/engine.h"
#include "api/jobspec.h"
#include "storage/schema.h"
#include "storage/stores.h"

namespace wheelwear {
namespace {

struct TempDir {
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "wheelwear-bench-XXXXXX").string();
    path = mkdtemp(tmpl.data());
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  std::filesystem::path path;
};

std::uintmax_t FileBytes(sqlite3* db, const std::filesystem::path& file) {
  sqlite3_exec(db, "PRAGMA wal_checkpoint(TRUNCATE)", nullptr, nullptr, nullptr);
  return std::filesystem::file_size(file);
}

// The v3 baseline: a file at schema version 3, written as that build wrote it.
std::uintmax_t StoreAsV3(const std::vector<v1::JobEvent>& events, const std::filesystem::path& f) {
  sqlite3* db = nullptr;
  sqlite3_open(f.c_str(), &db);
  sqlite3_exec(db, "PRAGMA journal_mode=WAL", nullptr, nullptr, nullptr);
  const auto migrations = storage::Migrations();
  for (int v = 0; v < 3; ++v) {
    sqlite3_exec(db, std::string(migrations[static_cast<size_t>(v)]).c_str(), nullptr, nullptr,
                 nullptr);
  }
  sqlite3_exec(db,
               "INSERT INTO jobs (job_id, state, spec, created_at_ms) VALUES ('j', 'RUNNING', "
               "x'', 1)",
               nullptr, nullptr, nullptr);
  const std::uintmax_t empty = FileBytes(db, f);
  sqlite3_stmt* event = nullptr;
  sqlite3_stmt* snapshot = nullptr;
  sqlite3_prepare_v2(db, "INSERT INTO job_events VALUES ('j', ?, 'e', ?)", -1, &event, nullptr);
  sqlite3_prepare_v2(db, "INSERT INTO profile_snapshots VALUES ('j', ?, ?, ?, ?, ?, ?)", -1,
                     &snapshot, nullptr);
  sqlite3_exec(db, "BEGIN", nullptr, nullptr, nullptr);
  for (const auto& e : events) {
    const std::string blob = e.SerializeAsString();
    sqlite3_bind_int64(event, 1, static_cast<sqlite3_int64>(e.seq()));
    sqlite3_bind_blob(event, 2, blob.data(), static_cast<int>(blob.size()), SQLITE_TRANSIENT);
    sqlite3_step(event);
    sqlite3_reset(event);
    if (!e.has_snapshot()) continue;
    const auto& s = e.snapshot();
    const std::string points = s.SerializeAsString();
    sqlite3_bind_text(snapshot, 1, wheelwear::v1::WheelName(s.wheel()), -1, SQLITE_STATIC);
    sqlite3_bind_int64(snapshot, 2, s.sequence());
    sqlite3_bind_double(snapshot, 3, s.simulated_time_s());
    sqlite3_bind_double(snapshot, 4, s.distance_m());
    sqlite3_bind_double(snapshot, 5, s.wear_volume_m3());
    sqlite3_bind_blob(snapshot, 6, points.data(), static_cast<int>(points.size()),
                      SQLITE_TRANSIENT);
    sqlite3_step(snapshot);
    sqlite3_reset(snapshot);
  }
  sqlite3_exec(db, "COMMIT", nullptr, nullptr, nullptr);
  sqlite3_finalize(event);
  sqlite3_finalize(snapshot);
  const std::uintmax_t full = FileBytes(db, f);
  sqlite3_close(db);
  return full - empty;
}

bool SameBits(const google::protobuf::RepeatedField<double>& a,
              const google::protobuf::RepeatedField<double>& b) {
  if (a.size() != b.size()) return false;
  for (int i = 0; i < a.size(); ++i) {
    if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) return false;
  }
  return true;
}

void BM_WearJobBytesPerSimulatedSecond(benchmark::State& state) {
  const std::string file =
      std::string(WHEELWEAR_SOURCE_DIR) + "/examples/thesis/45mph-aar-empty-T.json";
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  v1::JobSpec spec;
  simulation::Case c;
  if (api::ParseCaseJson(text.str(), &spec) || api::ToCase(spec, api::BuiltinProfiles(), &c)) {
    state.SkipWithError("case");
    return;
  }
  std::vector<v1::JobEvent> events;
  const api::JobRunOutcome outcome = api::RunJob(c, [&](v1::JobEvent e) {
    events.push_back(std::move(e));
    return true;
  });
  for (const auto& e : outcome.final_events) events.push_back(e);
  for (size_t i = 0; i < events.size(); ++i) events[i].set_seq(i + 1);
  const double simulated_s = c.dynamics.simulated_time_s;

  for (auto _ : state) {
    TempDir dir;
    const std::uintmax_t v3 = StoreAsV3(events, dir.path / "v3.db");
    std::unique_ptr<storage::Database> db;
    storage::Database::Open(dir.path / "now.db", &db);
    v1::Job job;
    job.set_job_id("j");
    storage::JobStore(db.get()).Create(job, 1, nullptr);
    const std::uintmax_t empty = FileBytes(db->handle(), dir.path / "now.db");
    const auto start = std::chrono::steady_clock::now();
    for (size_t i = 0; i < events.size(); i += 50) {
      const std::vector<v1::JobEvent> batch(
          events.begin() + static_cast<std::ptrdiff_t>(i),
          events.begin() + static_cast<std::ptrdiff_t>(std::min(i + 50, events.size())));
      if (!storage::EventLog(db.get()).Append("j", batch).ok()) state.SkipWithError("append");
    }
    const double append_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::uintmax_t now = FileBytes(db->handle(), dir.path / "now.db") - empty;
    // Every event back, bit for bit.
    std::vector<v1::JobEvent> back;
    storage::EventLog(db.get()).ReadAfter("j", 0, static_cast<int>(events.size()), &back);
    bool exact = back.size() == events.size();
    for (size_t i = 0; exact && i < events.size(); ++i) {
      if (events[i].has_snapshot()) {
        exact = SameBits(back[i].snapshot().y_m(), events[i].snapshot().y_m()) &&
                SameBits(back[i].snapshot().z_m(), events[i].snapshot().z_m());
      } else if (events[i].has_history()) {
        exact = SameBits(back[i].history().values(), events[i].history().values());
      } else {
        exact = back[i].SerializeAsString() == events[i].SerializeAsString();
      }
    }
    if (!exact) state.SkipWithError("an event does not read back exactly");
    state.counters["v3_bytes_per_sim_s"] = static_cast<double>(v3) / simulated_s;
    state.counters["bytes_per_sim_s"] = static_cast<double>(now) / simulated_s;
    state.counters["fraction_of_v3"] = static_cast<double>(now) / static_cast<double>(v3);
    state.counters["append_ms_per_sim_s"] = 1e3 * append_s / simulated_s;
    state.counters["events"] = static_cast<double>(events.size());
  }
}
BENCHMARK(BM_WearJobBytesPerSimulatedSecond)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace wheelwear
