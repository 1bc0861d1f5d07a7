// Contact geometry on one core. Issue 3's targets: the full table of one wheelset (301 shifts)
// in at most 5 ms; a lookup in at most 50 ns.
#include <benchmark/benchmark.h>

#include "sim/geometry/wheelset_geometry.h"
#include "sim/profile/builtin.h"

namespace wheelwear::geometry {
namespace {

WheelsetGeometry Make(const char* wheel, const char* rail, const TrackSetup& track) {
  const auto w = *profile::BuiltinProfile(wheel);
  const auto r = *profile::BuiltinProfile(rail);
  return WheelsetGeometry(w, w, r, r, track);
}

void BM_TableAar132Re(benchmark::State& state) {
  const WheelsetGeometry g = Make("aar-1in20", "rail-132re", TrackSetup{});
  for (auto _ : state) benchmark::DoNotOptimize(g.CalcTable());
}
BENCHMARK(BM_TableAar132Re)->Unit(benchmark::kMillisecond);

void BM_TableS1002Uic60(benchmark::State& state) {
  TrackSetup t;
  t.rail_gauge_m = 1.435;
  t.gauge_depth_m = 0.014;
  t.flange_back_distance_m = 1.360;
  t.left_nominal_radius_m = t.right_nominal_radius_m = 0.46;
  const WheelsetGeometry g = Make("s1002", "uic60", t);
  for (auto _ : state) benchmark::DoNotOptimize(g.CalcTable());
}
BENCHMARK(BM_TableS1002Uic60)->Unit(benchmark::kMillisecond);

// A rebuild after wear: a new left wheel profile, then the table.
void BM_RebuildAfterProfileChange(benchmark::State& state) {
  WheelsetGeometry g = Make("aar-1in20", "rail-132re", TrackSetup{});
  const auto w = *profile::BuiltinProfile("aar-1in20");
  for (auto _ : state) {
    g.SetWheel(true, w);
    benchmark::DoNotOptimize(g.CalcTable());
  }
}
BENCHMARK(BM_RebuildAfterProfileChange)->Unit(benchmark::kMillisecond);

void BM_Lookup(benchmark::State& state) {
  const ContactTable t = Make("aar-1in20", "rail-132re", TrackSetup{}).CalcTable();
  double y = -0.0123;
  for (auto _ : state) {
    benchmark::DoNotOptimize(t.Lookup(y));
    y = y > 0.0123 ? -0.0123 : y + 1.7e-5;
  }
}
BENCHMARK(BM_Lookup);

// What the wear process pays after a profile change: a lazy table (the centre's block of 16
// rows), then the blocks the wheelset reaches, here shifts up to +/-3 mm (4 blocks).
void BM_LazyRebuildAfterProfileChange(benchmark::State& state) {
  WheelsetGeometry g = Make("aar-1in20", "rail-132re", TrackSetup{});
  const auto w = *profile::BuiltinProfile("aar-1in20");
  for (auto _ : state) {
    g.SetWheel(true, w);
    const ContactTable t = g.LazyTable();
    benchmark::DoNotOptimize(t.Lookup(-0.003));
    benchmark::DoNotOptimize(t.Lookup(0.003));
  }
}
BENCHMARK(BM_LazyRebuildAfterProfileChange)->Unit(benchmark::kMillisecond);

void BM_LazyLookup(benchmark::State& state) {
  const ContactTable t = Make("aar-1in20", "rail-132re", TrackSetup{}).LazyTable();
  for (double y = -0.0123; y < 0.0124; y += 1e-4) t.Lookup(y);  // every block made
  double y = -0.0123;
  for (auto _ : state) {
    benchmark::DoNotOptimize(t.Lookup(y));
    y = y > 0.0123 ? -0.0123 : y + 1.7e-5;
  }
}
BENCHMARK(BM_LazyLookup);

}  // namespace
}  // namespace wheelwear::geometry
