// The thesis presets (examples/thesis/) read the alignment one way, and their F cases' amplitude
// follows one stated rule (docs/model.md, "The nine presets"). A regression check of that
// calibration, not a validation: the thesis does not say how much it raised its alignment.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include <gtest/gtest.h>

#include "api/jobspec.h"

namespace wheelwear::simulation {
namespace {

const std::filesystem::path kPresets =
    std::filesystem::path(WHEELWEAR_SOURCE_DIR) / "examples/thesis";

wheelwear::v1::JobSpec Preset(const std::string& name) {
  std::ifstream in(kPresets / (name + ".json"));
  std::stringstream text;
  text << in.rdbuf();
  wheelwear::v1::JobSpec spec;
  EXPECT_EQ(api::ParseCaseJson(text.str(), &spec), std::nullopt) << name;
  return spec;
}

// The front wheelset's flange contact time fraction over the preset's dynamics alone (10 s, its
// seed, one point per wheel as the preset) at an amplitude multiplier.
double FrontFlangeFraction(wheelwear::v1::JobSpec spec, double amplitude_multiplier) {
  spec.mutable_track()->set_amplitude_multiplier(amplitude_multiplier);
  spec.set_dynamics_only(true);
  Case c;
  EXPECT_EQ(api::ToCase(spec, api::BuiltinProfiles(), &c), std::nullopt);
  const CaseResult r = RunCase(c);
  EXPECT_TRUE(r.completed()) << r.reason;
  return r.summary.flange_contact_time_fraction_front;
}

// Every preset reads the spectrum as the thesis' runs show it (docs/model.md, "Track"), and runs
// the thesis' contact: one point per wheel and FASTSIM as Kalker wrote it, not corrected to the
// exact theory (docs/model.md, "FASTSIM corrected to the exact theory").
TEST(Presets, EveryPresetReadsTheAlignmentAsTheThesisRuns) {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kPresets)) {
    if (entry.path().extension() != ".json") continue;
    const auto spec = Preset(entry.path().stem().string());
    EXPECT_EQ(spec.track().alignment_scale(), wheelwear::v1::ALIGNMENT_SCALE_THESIS_RUNS)
        << entry.path();
    EXPECT_EQ(spec.contact_patches_per_wheel(), 1u) << entry.path();
    Case c;
    ASSERT_EQ(api::ToCase(spec, api::BuiltinProfiles(), &c), std::nullopt) << entry.path();
    EXPECT_EQ(c.vehicle.fastsim_correction, contact::FastsimCorrection::kNone) << entry.path();
    // The thesis' forces grid, unless the preset names its own (the 80 mph hunting case's 30).
    const auto thesis_or = [](unsigned given) { return given != 0 ? static_cast<int>(given) : 10; };
    EXPECT_EQ(c.vehicle.fastsim_nx, thesis_or(spec.fastsim_grid_nx())) << entry.path();
    EXPECT_EQ(c.vehicle.fastsim_ny, thesis_or(spec.fastsim_grid_ny())) << entry.path();
    ++n;
  }
  EXPECT_EQ(n, 11);  // the nine of Fig. 38 and the two dynamics-only cases
}

// The forces' grid left unset: 6 x 6 where the exact correction applies (Hertzian patches; as
// close to the exact theory as 10 x 10, tests/unit/contact_exact_correction_test.cc), else the
// thesis' 10 x 10; a grid the case gives is kept.
TEST(Presets, TheForcesGridFollowsTheCreepModel) {
  auto grid = [](void (*change)(wheelwear::v1::JobSpec*)) {
    wheelwear::v1::JobSpec spec = Preset("45mph-aar-empty-T");
    spec.set_creep_force_model(wheelwear::v1::CREEP_FORCE_MODEL_UNSPECIFIED);
    change(&spec);
    Case c;
    EXPECT_EQ(api::ToCase(spec, api::BuiltinProfiles(), &c), std::nullopt);
    return std::pair{c.vehicle.fastsim_nx, c.vehicle.fastsim_ny};
  };
  EXPECT_EQ(grid([](wheelwear::v1::JobSpec*) {}), std::pair(6, 6));
  EXPECT_EQ(grid([](wheelwear::v1::JobSpec* s) {
              s->set_creep_force_model(wheelwear::v1::CREEP_FORCE_MODEL_FASTSIM);
            }),
            std::pair(10, 10));
  EXPECT_EQ(grid([](wheelwear::v1::JobSpec* s) {
              s->set_contact_model(wheelwear::v1::CONTACT_MODEL_KIK_PIOTROWSKI);
            }),
            std::pair(10, 10));
  EXPECT_EQ(grid([](wheelwear::v1::JobSpec* s) { s->set_fastsim_grid_nx(8); }), std::pair(8, 6));
}

// An F case's multiplier is the smallest on a grid of 0.5 at which its dynamics put the front
// wheelset on its flange at least 2 % of the time.
TEST(Presets, TheFCasesAmplitudeIsTheSmallestGivingTwoPercentFrontFlangeContact) {
  for (const char* name :
       {"45mph-aar-empty-F", "45mph-aar-empty-F-sc004", "45mph-heumann-empty-F"}) {
    SCOPED_TRACE(name);
    const auto spec = Preset(name);
    const double m = spec.track().amplitude_multiplier();
    EXPECT_EQ(std::fmod(m, 0.5), 0.0);
    EXPECT_GE(FrontFlangeFraction(spec, m), 0.02);
    EXPECT_LT(FrontFlangeFraction(spec, m - 0.5), 0.02);
  }
}

}  // namespace
}  // namespace wheelwear::simulation
