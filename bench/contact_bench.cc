// Contact mechanics on one core: FASTSIM with and without local outputs, Hertz, Kalker.
// Issue 4's targets: 20 x 20 FASTSIM with all local outputs <= 10 us; totals-only faster.
#include <cmath>
#include <limits>

#include <benchmark/benchmark.h>

#include "api/wheelset_contact.h"
#include "sim/contact/exact_correction.h"
#include "sim/contact/fastsim.h"
#include "sim/contact/hertz.h"
#include "sim/contact/kalker.h"

namespace wheelwear::contact {
namespace {

// A tread contact of the empty hopper car in partial slip with spin.
FastsimInput TreadCase() {
  FastsimInput in;
  in.a_m = 5.5e-3;
  in.b_m = 4.0e-3;
  in.normal_force_n = 70e3;
  in.friction_coefficient = 0.5;
  in.creep_x = 4e-4;
  in.creep_y = -3e-4;
  in.spin_per_m = 0.05;
  in.shear_modulus_pa = 79.6e9;
  in.poisson_ratio = 0.3;
  return in;
}

// Arguments: the grid (n x n) and the kernel (0: the one the CPU allows, 1: scalar). Every cell
// of the grid is in contact (the strips cover the ellipse): the counter per_cell is the time
// per element in contact (issue 23: at most 7 ns with the local outputs).
Fastsim MakeFastsim(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Fastsim f(n, n, state.range(1) == 1 ? FastsimKernel::kScalar : FastsimKernel::kAuto);
  state.SetLabel(f.vectorized() ? "avx2" : "scalar");
  state.counters["per_cell"] =
      benchmark::Counter(static_cast<double>(n * n), benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
  return f;
}

void BM_FastsimField(benchmark::State& state) {
  const Fastsim fastsim = MakeFastsim(state);
  FastsimField field(fastsim.nx(), fastsim.ny());
  FastsimInput in = TreadCase();
  for (auto _ : state) {
    fastsim.CalcField(in, &field);
    benchmark::DoNotOptimize(field.work_local_n);
    in.creep_y = -in.creep_y;  // keep the compiler from hoisting the work
  }
}
BENCHMARK(BM_FastsimField)->ArgsProduct({{10, 20, 40}, {0, 1}});

void BM_FastsimTotals(benchmark::State& state) {
  const Fastsim fastsim = MakeFastsim(state);
  FastsimInput in = TreadCase();
  for (auto _ : state) {
    benchmark::DoNotOptimize(fastsim.CalcTotals(in));
    in.creep_y = -in.creep_y;
  }
}
BENCHMARK(BM_FastsimTotals)->ArgsProduct({{10, 20, 40}, {0, 1}});

// The same with the totals corrected to the exact theory (sim/contact/exact_correction.h): the
// correction's own cost is the difference to BM_FastsimTotals and BM_FastsimField.
void BM_FastsimTotalsExact(benchmark::State& state) {
  const Fastsim fastsim = MakeFastsim(state);
  FastsimInput in = TreadCase();
  in.correction = FastsimCorrection::kExact;
  benchmark::DoNotOptimize(fastsim.CalcTotals(in));  // the grid's correction made before timing
  for (auto _ : state) {
    benchmark::DoNotOptimize(fastsim.CalcTotals(in));
    in.creep_y = -in.creep_y;
  }
}
BENCHMARK(BM_FastsimTotalsExact)->ArgsProduct({{10, 20}, {0}});

void BM_FastsimFieldExact(benchmark::State& state) {
  const Fastsim fastsim = MakeFastsim(state);
  FastsimField field(fastsim.nx(), fastsim.ny());
  FastsimInput in = TreadCase();
  in.correction = FastsimCorrection::kExact;
  fastsim.CalcField(in, &field);
  for (auto _ : state) {
    fastsim.CalcField(in, &field);
    benchmark::DoNotOptimize(field.work_local_n);
    in.creep_y = -in.creep_y;
  }
}
BENCHMARK(BM_FastsimFieldExact)->ArgsProduct({{20}, {0}});

// Making one grid's correction: FASTSIM on every node of the table.
void BM_ExactCorrectionMade(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const ExactCorrection made(n, n, TractionBound::kParabolic);
    benchmark::DoNotOptimize(made.AtNode(kCorrectionNodes - 1));
  }
}
BENCHMARK(BM_ExactCorrectionMade)->Arg(10)->Arg(20)->Unit(benchmark::kMillisecond);

void BM_FastsimFullSlip(benchmark::State& state) {
  const Fastsim fastsim = MakeFastsim(state);
  FastsimField field(fastsim.nx(), fastsim.ny());
  FastsimInput in = TreadCase();
  in.creep_x = 0.02;
  for (auto _ : state) {
    fastsim.CalcField(in, &field);
    benchmark::DoNotOptimize(field.work_local_n);
    in.creep_y = -in.creep_y;
  }
}
BENCHMARK(BM_FastsimFullSlip)->ArgsProduct({{20}, {0, 1}});

void BM_WheelRailHertz(benchmark::State& state) {
  double r = 0.42;
  for (auto _ : state) {
    benchmark::DoNotOptimize(CalcWheelRailHertz(r, 0.0, std::numeric_limits<double>::infinity(),
                                                0.254, 70e3, 206.8e9, 0.3));
    r = r == 0.42 ? 0.4201 : 0.42;
  }
}
BENCHMARK(BM_WheelRailHertz);

void BM_KalkerCoefficients(benchmark::State& state) {
  double ratio = 1.3;
  for (auto _ : state) {
    benchmark::DoNotOptimize(CalcKalkerCoefficients(ratio, 0.3));
    ratio = ratio == 1.3 ? 1.31 : 1.3;
  }
}
BENCHMARK(BM_KalkerCoefficients);

// `wheelwear wheelset-contact` in process: both wheels of the thesis' wheelset at one position
// (its profiles prepared, two rows solved, every patch pressed to its load by Hertz, or by Kik and
// Piotrowski's patch (the second argument 1), and FASTSIM 20 x 20): at 3 mm on the treads, and at
// 8 mm on the left flange.
void BM_WheelsetContact(benchmark::State& state) {
  wheelwear::v1::EvaluateWheelsetContactRequest r;
  r.set_contact_model(state.range(1) == 1 ? wheelwear::v1::CONTACT_MODEL_KIK_PIOTROWSKI
                                          : wheelwear::v1::CONTACT_MODEL_HERTZ);
  r.mutable_left_wheel()->set_name("aar-1in20");
  r.mutable_left_rail()->set_name("rail-132re");
  r.set_shift_m(static_cast<double>(state.range(0)) * 1e-3);
  r.set_yaw_rad(2e-3);
  r.set_vertical_load_n(60e3);
  r.set_speed_m_per_s(20);
  const api::ProfileLookup lookup = api::BuiltinProfiles();
  for (auto _ : state) {
    wheelwear::v1::EvaluateWheelsetContactResponse out;
    benchmark::DoNotOptimize(api::EvaluateWheelsetContact(r, lookup, &out).ok());
  }
}
BENCHMARK(BM_WheelsetContact)
    ->ArgsProduct({{3, 8}, {0, 1}})
    ->ArgNames({"shift_mm", "kp"})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace wheelwear::contact
