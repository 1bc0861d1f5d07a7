// Lives on several threads (sim/simulation/life.h): run by the ThreadSanitizer pass.
#include <memory>

#include <gtest/gtest.h>

#include "sim/simulation/life.h"
#include "tests/unit/life_cases.h"

namespace wheelwear::simulation {
namespace {

// The same case and seed give the same life, bit for bit, and the samples' side-by-side
// threads do not change it.
TEST(Life, DeterministicForASeedWhateverTheThreads) {
  const Case c = TangentCase(1.0);
  LifeSettings s = ShortLife(c, 2e-4);
  s.target_distance_m = 1500e3;
  s.samples = 3;
  s.threads = 1;
  const LifeResult a = RunLife(c, s);
  s.threads = 2;
  const LifeResult b = RunLife(c, s);
  ASSERT_EQ(a.samples.size(), 3u);
  for (size_t i = 0; i < a.samples.size(); ++i) {
    EXPECT_EQ(a.samples[i].friction_factor, b.samples[i].friction_factor);
    EXPECT_EQ(a.samples[i].wear_factor, b.samples[i].wear_factor);
    ASSERT_EQ(a.samples[i].steps.size(), b.samples[i].steps.size());
    for (size_t k = 0; k < a.samples[i].steps.size(); ++k) {
      EXPECT_EQ(a.samples[i].steps[k].distance_m, b.samples[i].steps[k].distance_m);
      EXPECT_EQ(a.samples[i].steps[k].profiles[1].z_m, b.samples[i].steps[k].profiles[1].z_m);
    }
  }
  // With samples, every nominal step carries each measure's P10 and P90 over them; at distance
  // 0 all samples have the new wheels, so the band is closed there.
  for (const LifeStep& step : a.samples[0].steps) {
    for (const LifeWheel& w : step.wheels) {
      ASSERT_TRUE(w.p10 && w.p90 && w.measures);
      EXPECT_LE(w.p10->flange_thickness_m, w.p90->flange_thickness_m);
      EXPECT_LE(w.p10->hollow_m, w.p90->hollow_m);
      if (step.distance_m == 0) {
        EXPECT_EQ(w.p10->hollow_m, w.measures->hollow_m);
      }
    }
  }
  // Sample 0 is the nominal case; the others drew their factors.
  EXPECT_EQ(a.samples[0].friction_factor, 1.0);
  EXPECT_NE(a.samples[1].friction_factor, 1.0);
  EXPECT_NE(a.samples[2].wear_factor, 1.0);
}

// A sample's operating cases run side by side on the threads the samples leave over: the same
// life bit for bit as one after the other, and the same runs counted.
TEST(Life, OperatingCasesSideBySideGiveTheSameLife) {
  const Case a = TangentCase(1.0);
  Case b = a;
  b.vehicle.speed_m_per_s = 15.0;
  b.vehicle.friction_coefficient = 0.3;
  LifeSettings s = ShortLife(a, 1e-4);
  s.target_distance_m = 1e9;  // ended by max_steps instead
  s.max_steps = 4;
  s.operating_cases = {{"fast", 1.0, std::make_shared<const Case>(a)},
                       {"slow", 3.0, std::make_shared<const Case>(b)}};
  s.threads = 1;
  const LifeResult one = RunLife(a, s);
  s.threads = 2;
  const LifeResult two = RunLife(a, s);
  EXPECT_EQ(one.reason, two.reason);
  const LifeSample& x = one.samples[0];
  const LifeSample& y = two.samples[0];
  ASSERT_GE(x.steps.size(), 3u);
  EXPECT_EQ(x.runs, y.runs);
  ASSERT_EQ(x.steps.size(), y.steps.size());
  for (size_t k = 0; k < x.steps.size(); ++k) {
    EXPECT_EQ(x.steps[k].distance_m, y.steps[k].distance_m) << k;
    for (int w = 0; w < 4; ++w) {
      EXPECT_EQ(x.steps[k].profiles[w].z_m, y.steps[k].profiles[w].z_m) << k << " " << w;
    }
  }
}

}  // namespace
}  // namespace wheelwear::simulation
