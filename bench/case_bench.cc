// Whole cases on one core. Issue 6's target: the 45 mph AAR empty tread case (10 s, 1e-3 s step,
// every profile update) in at most 2 s, peak memory under 200 MB (measured with /usr/bin/time,
// see the issue note).
#include <fstream>
#include <sstream>

#include <benchmark/benchmark.h>

#include "api/jobspec.h"

namespace wheelwear {
namespace {

// An example case file as the CLI reads it; false (the benchmark skipped) when it does not load.
bool LoadExample(benchmark::State& state, const char* file, const char* folder, simulation::Case* c,
                 void (*spec_edit)(v1::JobSpec*) = nullptr) {
  const std::string dir = std::string(WHEELWEAR_SOURCE_DIR) + "/examples/" + folder;
  std::ifstream in(dir + "/" + file);
  std::stringstream text;
  text << in.rdbuf();
  v1::JobSpec spec;
  if (api::ParseCaseJson(text.str(), &spec) || api::InlineCaseFiles(dir, &spec)) {
    state.SkipWithError("case file");
    return false;
  }
  if (spec_edit != nullptr) spec_edit(&spec);
  if (api::ToCase(spec, api::BuiltinProfiles(), c)) {
    state.SkipWithError("case");
    return false;
  }
  return true;
}

// `spec_edit` changes the case's spec before it is converted (the patch model, say).
void RunPreset(benchmark::State& state, const char* file, const char* folder = "thesis",
               void (*spec_edit)(v1::JobSpec*) = nullptr) {
  simulation::Case c;
  if (!LoadExample(state, file, folder, &c, spec_edit)) return;
  for (auto _ : state) {
    const simulation::CaseResult r = simulation::RunCase(c);
    benchmark::DoNotOptimize(r.wheels[0].volume_m3);
    state.counters["changes_LF"] = r.wheels[0].profile_changes;
    // Simulated seconds per wall second (issue 18's target: 40 on the example route, with wear).
    state.counters["x_real_time"] =
        benchmark::Counter(r.summary.simulated_time_s, benchmark::Counter::kIsRate);
  }
}

void BM_Aar45EmptyTread(benchmark::State& state) { RunPreset(state, "45mph-aar-empty-T.json"); }
BENCHMARK(BM_Aar45EmptyTread)->Unit(benchmark::kMillisecond)->Iterations(1);

// The same preset with every patch, Hertz's and then Kik and Piotrowski's (issue 17's target:
// the non-Hertzian run within 1.5 times the Hertz one).
void EveryPatchHertz(v1::JobSpec* spec) { spec->set_contact_patches_per_wheel(0); }
void EveryPatchNonHertz(v1::JobSpec* spec) {
  spec->set_contact_patches_per_wheel(0);
  spec->set_contact_model(v1::CONTACT_MODEL_KIK_PIOTROWSKI);
}
void BM_Aar45EmptyTreadEveryPatchHertz(benchmark::State& state) {
  RunPreset(state, "45mph-aar-empty-T.json", "thesis", EveryPatchHertz);
}
BENCHMARK(BM_Aar45EmptyTreadEveryPatchHertz)->Unit(benchmark::kMillisecond)->Iterations(1);
void BM_Aar45EmptyTreadEveryPatchNonHertz(benchmark::State& state) {
  RunPreset(state, "45mph-aar-empty-T.json", "thesis", EveryPatchNonHertz);
}
BENCHMARK(BM_Aar45EmptyTreadEveryPatchNonHertz)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_Dynamics45Empty(benchmark::State& state) { RunPreset(state, "dynamics-45mph-empty.json"); }
BENCHMARK(BM_Dynamics45Empty)->Unit(benchmark::kMillisecond)->Iterations(2);

// The example freight line (4 km, curves of 2000 to 300 m) with wear, Hertz contact.
void BM_FreightLineAar(benchmark::State& state) {
  RunPreset(state, "freight-line-aar-1in20.json", "routes");
}
BENCHMARK(BM_FreightLineAar)->Unit(benchmark::kMillisecond)->Iterations(1);
// The same with FASTSIM uncorrected (the thesis' creep forces): the exact correction's cost on a
// whole case is the difference.
void UncorrectedFastsim(v1::JobSpec* spec) {
  spec->set_creep_force_model(v1::CREEP_FORCE_MODEL_FASTSIM);
}
void BM_FreightLineAarUncorrected(benchmark::State& state) {
  RunPreset(state, "freight-line-aar-1in20.json", "routes", UncorrectedFastsim);
}
BENCHMARK(BM_FreightLineAarUncorrected)->Unit(benchmark::kMillisecond)->Iterations(1);

// Issue 19's life: the tangent example to 300,000 km (its 3 s runs, 0.2 mm steps), one sample
// on one core; the target is 60 s for the example route.
void BM_LifeTangentAar(benchmark::State& state) {
  simulation::Case c;
  if (!LoadExample(state, "aar-1in20-tangent.json", "life", &c)) return;
  for (auto _ : state) {
    const simulation::LifeResult r = simulation::RunLife(c, *c.life);
    benchmark::DoNotOptimize(r.samples[0].steps.size());
    state.counters["steps"] = static_cast<double>(r.samples[0].steps.size());
    state.counters["runs"] = r.samples[0].runs;
  }
}
BENCHMARK(BM_LifeTangentAar)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace wheelwear
