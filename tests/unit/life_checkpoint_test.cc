// A life stopped part-way goes on from its checkpoint to the end an uninterrupted life reaches,
// to the bit (sim/simulation/life.h, LifeCheckpointing). Run by the ThreadSanitizer pass.
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "sim/simulation/life.h"
#include "tests/unit/life_cases.h"

namespace wheelwear::simulation {
namespace {

// The same life, step by step and bit for bit. The resumed one's steps before its checkpoint
// carry no profiles (they were reported when taken): the profiles are compared where it has
// them, and every sample's last step has them.
void ExpectSameLife(const LifeResult& a, const LifeResult& b) {
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.reason, b.reason);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (size_t i = 0; i < a.samples.size(); ++i) {
    const LifeSample& x = a.samples[i];
    const LifeSample& y = b.samples[i];
    EXPECT_EQ(x.runs, y.runs) << i;
    EXPECT_EQ(x.reason, y.reason) << i;
    ASSERT_EQ(x.steps.size(), y.steps.size()) << i;
    if (!y.steps.empty()) {
      for (const profile::Profile& p : y.steps.back().profiles) EXPECT_FALSE(p.z_m.empty()) << i;
    }
    for (size_t k = 0; k < x.steps.size(); ++k) {
      const LifeStep& p = x.steps[k];
      const LifeStep& q = y.steps[k];
      EXPECT_EQ(p.distance_m, q.distance_m) << i << " " << k;
      EXPECT_EQ(p.wear_step_m, q.wear_step_m) << i << " " << k;
      EXPECT_EQ(p.error_estimate_m, q.error_estimate_m) << i << " " << k;
      for (int w = 0; w < 4; ++w) {
        EXPECT_EQ(p.wheels[w].volume_m3, q.wheels[w].volume_m3) << i << " " << k << " " << w;
        ASSERT_EQ(p.wheels[w].measures.has_value(), q.wheels[w].measures.has_value());
        if (p.wheels[w].measures) {
          EXPECT_EQ(p.wheels[w].measures->flange_thickness_m,
                    q.wheels[w].measures->flange_thickness_m);
          EXPECT_EQ(p.wheels[w].measures->hollow_m, q.wheels[w].measures->hollow_m);
        }
        if (!q.profiles[w].z_m.empty()) {
          EXPECT_EQ(p.profiles[w].z_m, q.profiles[w].z_m) << k;
        }
      }
    }
    for (int w = 0; w < 4; ++w) {
      EXPECT_EQ(x.wheels[w].reached, y.wheels[w].reached);
      EXPECT_EQ(x.wheels[w].distance_m, y.wheels[w].distance_m);
      EXPECT_EQ(x.wheels[w].error_m, y.wheels[w].error_m);
      EXPECT_EQ(x.wheels[w].governing, y.wheels[w].governing);
    }
  }
  for (int w = 0; w < 4; ++w) {
    EXPECT_EQ(a.km_to_limit[w].p50_m, b.km_to_limit[w].p50_m);
    EXPECT_EQ(a.km_to_limit[w].p90_m, b.km_to_limit[w].p90_m);
  }
}

// Cancelled at step `stop_at` of sample `stopping` (counted from 1), with a checkpoint after
// every step; returns the last checkpoint.
LifeCheckpoint StopAt(const Case& c, const LifeSettings& s, int stop_at, int stopping = 0) {
  std::optional<LifeCheckpoint> last;
  LifeCheckpointing cp;
  cp.due = [] { return true; };
  cp.save = [&](const LifeCheckpoint& k) { last = k; };
  int steps = 0;
  const LifeResult r = RunLife(
      c, s,
      [&](int sample, const LifeStep&, double) { return sample != stopping || ++steps < stop_at; },
      cp);
  EXPECT_EQ(r.reason, "cancelled");
  EXPECT_TRUE(last.has_value());
  return last ? *last : LifeCheckpoint{};
}

// One sample: stopped at its second step, it goes on from there without taking its steps again
// (the step callback sees only the later ones), to the uninterrupted life.
TEST(LifeCheckpoint, AStoppedLifeGoesOnToTheUninterruptedEnd) {
  const Case c = TangentCase(2.0);
  LifeSettings s = ShortLife(c, 1e-4);
  s.tolerance_m = 2.5e-6;  // tight: the step control shortens the steps, and its state matters
  const LifeResult whole = RunLife(c, s);
  ASSERT_TRUE(whole.completed()) << whole.reason;
  // The right front wheel reaches its limit after the checkpoint: the km to it is interpolated
  // from a step before the checkpoint and one after.
  ASSERT_GE(whole.samples[0].steps.size(), 4u);
  ASSERT_TRUE(whole.samples[0].wheels[1].reached);
  EXPECT_GT(whole.samples[0].wheels[1].distance_m, whole.samples[0].steps[1].distance_m);

  const LifeCheckpoint k = StopAt(c, s, 2);
  ASSERT_EQ(k.samples.size(), 1u);
  ASSERT_TRUE(k.samples[0].has_value());
  EXPECT_FALSE(k.samples[0]->ended);
  ASSERT_EQ(k.samples[0]->sample.steps.size(), 2u);
  // Only the last step keeps its profiles: a checkpoint does not grow with them.
  EXPECT_TRUE(k.samples[0]->sample.steps[0].profiles[0].z_m.empty());
  EXPECT_FALSE(k.samples[0]->sample.steps[1].profiles[0].z_m.empty());

  LifeCheckpointing from;
  from.resume = &k;
  std::vector<double> seen;
  const LifeResult resumed = RunLife(
      c, s,
      [&](int, const LifeStep& step, double) {
        seen.push_back(step.distance_m);
        return true;
      },
      from);
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.front(), whole.samples[0].steps[2].distance_m);
  EXPECT_EQ(seen.size(), whole.samples[0].steps.size() - 2);
  ExpectSameLife(whole, resumed);
}

// Samples on two threads, stopped while some run: the ended ones are taken as they were, the
// others go on from their own last steps; P10-P90 and the km to the limits are the same.
TEST(LifeCheckpoint, SamplesOnThreadsGoOnEachFromItsOwnStep) {
  const Case c = TangentCase(2.0);
  LifeSettings s = ShortLife(c, 1e-4);
  s.target_distance_m = 1500e3;
  s.samples = 3;
  s.threads = 2;
  const LifeResult whole = RunLife(c, s);
  ASSERT_TRUE(whole.completed()) << whole.reason;

  const LifeCheckpoint k = StopAt(c, s, 3);
  ASSERT_EQ(k.samples.size(), 3u);
  LifeCheckpointing from;
  from.resume = &k;
  const LifeResult resumed = RunLife(c, s, {}, from);
  ExpectSameLife(whole, resumed);
  // The nominal sample's bands come from every sample's measures.
  for (size_t n = 0; n < whole.samples[0].steps.size(); ++n) {
    const LifeWheel& a = whole.samples[0].steps[n].wheels[1];
    const LifeWheel& b = resumed.samples[0].steps[n].wheels[1];
    ASSERT_TRUE(a.p10 && b.p10 && a.p90 && b.p90);
    EXPECT_EQ(a.p10->flange_thickness_m, b.p10->flange_thickness_m) << n;
    EXPECT_EQ(a.p90->hollow_m, b.p90->hollow_m) << n;
  }
}

// A sample that had ended when the checkpoint was taken is not run again.
TEST(LifeCheckpoint, AnEndedSampleIsNotRunAgain) {
  const Case c = TangentCase(2.0);
  LifeSettings s = ShortLife(c, 1e-4);
  s.target_distance_m = 1000e3;
  s.samples = 2;
  s.threads = 1;  // sample 0 ends before sample 1 begins
  const LifeCheckpoint last = StopAt(c, s, 2, /*stopping=*/1);
  ASSERT_EQ(last.samples.size(), 2u);
  ASSERT_TRUE(last.samples[0] && last.samples[1]);
  EXPECT_TRUE(last.samples[0]->ended);
  EXPECT_FALSE(last.samples[1]->ended);
  LifeCheckpointing from;
  from.resume = &last;
  int nominal_steps = 0;
  const LifeResult resumed = RunLife(
      c, s,
      [&](int sample, const LifeStep&, double) {
        nominal_steps += sample == 0 ? 1 : 0;
        return true;
      },
      from);
  EXPECT_EQ(nominal_steps, 0);
  ExpectSameLife(RunLife(c, s), resumed);
}

}  // namespace
}  // namespace wheelwear::simulation
