// Storage on a real file. Issue 7's targets: 100,000 events appended in batches in under 1 s;
// the full wear history of one wheel, 500 snapshots of 1,000 points, read in under 50 ms.
#include <unistd.h>

#include <filesystem>

#include <benchmark/benchmark.h>

#include "storage/codec.h"
#include "storage/stores.h"

namespace wheelwear::storage {
namespace {

struct TempDb {
  TempDb() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "wheelwear-bench-XXXXXX").string();
    dir = mkdtemp(tmpl.data());
    Database::Open(dir / Database::kFileName, &db);
    v1::Job j;
    j.set_job_id("j");
    JobStore(db.get()).Create(j, 1, nullptr);
  }
  ~TempDb() {
    db.reset();
    std::filesystem::remove_all(dir);
  }
  std::filesystem::path dir;
  std::unique_ptr<Database> db;
};

void BM_Append100kEventsInBatchesOf1000(benchmark::State& state) {
  for (auto _ : state) {
    state.PauseTiming();
    TempDb t;
    EventLog log(t.db.get());
    std::vector<v1::JobEvent> batch(1000);
    state.ResumeTiming();
    for (int b = 0; b < 100; ++b) {
      for (int i = 0; i < 1000; ++i) {
        batch[static_cast<size_t>(i)].set_seq(static_cast<std::uint64_t>(b * 1000 + i + 1));
        batch[static_cast<size_t>(i)].mutable_progress()->set_fraction(i * 1e-3);
      }
      log.Append("j", batch);
    }
  }
}
BENCHMARK(BM_Append100kEventsInBatchesOf1000)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_ReadHistory500x1000(benchmark::State& state) {
  TempDb t;
  SnapshotStore store(t.db.get());
  for (int k = 0; k < 500; ++k) {
    v1::ProfileSnapshot s;
    s.set_wheel(v1::WHEEL_LF);
    s.set_sequence(static_cast<std::uint32_t>(k));
    s.set_distance_m(k * 0.4);
    for (int i = 0; i < 1000; ++i) {
      s.add_y_m(i * 1e-4);
      s.add_z_m(i * 1e-6 + k * 1e-7);
    }
    store.Put("j", s);
  }
  for (auto _ : state) {
    std::vector<v1::ProfileSnapshot> h;
    store.History("j", v1::WHEEL_LF, 0, 0, &h);
    benchmark::DoNotOptimize(h.size());
  }
}
BENCHMARK(BM_ReadHistory500x1000)->Unit(benchmark::kMillisecond);

// The codec's cost per snapshot of 1,400 points (a worn AAR profile's size): a delta whose change
// is confined to a band, as a profile update makes, encoded and decoded.
void BM_SnapshotDelta1400(benchmark::State& state) {
  ProfilePoints base;
  for (int i = 0; i < 1400; ++i) {
    base.y_m.push_back(-0.07 + 1e-4 * i);
    base.z_m.push_back(0.05 * base.y_m.back());
  }
  ProfilePoints worn = base;
  for (int i = 500; i < 900; ++i)
    worn.z_m[static_cast<size_t>(i)] += 1e-7 * (i - 500) * (900 - i) / 4e4;
  const bool decode = state.range(0) == 1;
  const std::string blob = EncodePoints(worn, &base, {1, 0});
  ProfilePoints out;
  for (auto _ : state) {
    if (decode) {
      DecodePoints(SnapshotEncoding::kDelta, blob, &base, "bench", &out);
      benchmark::DoNotOptimize(out.z_m.data());
    } else {
      benchmark::DoNotOptimize(EncodePoints(worn, &base, {1, 0}).size());
    }
  }
  state.counters["bytes"] = static_cast<double>(blob.size());
}
BENCHMARK(BM_SnapshotDelta1400)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace wheelwear::storage
