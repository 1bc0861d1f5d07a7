// Wheel life over mileage (sim/simulation/life.h).
#include "sim/simulation/life.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "sim/profile/builtin.h"
#include "sim/profile/smooth.h"
#include "sim/track/route.h"
#include "sim/wear/wheel_wear.h"
#include "tests/unit/life_cases.h"

namespace wheelwear::simulation {
namespace {

// Profile `p` on the wear grid, unsmoothed (resampled only), as a life carries its worn
// profiles.
profile::SmoothProfile OnWearGrid(const Case& c, const profile::Profile& p) {
  profile::SmoothingOptions resample = c.geometry.smoothing;
  resample.cutoff_wavelength_m = 0;
  return profile::SmoothProfile(p, resample);
}

// The wear depth of profile `p` (on the wear grid, as a life's worn profiles are) below the new
// profile of case `c`, normal to the surface at each of its points: vertically it is 1/cos of
// the slope deeper on a flank.
std::vector<double> NormalWearDepth(const Case& c, const profile::Profile& p) {
  const profile::SmoothProfile before = OnWearGrid(c, c.wheel);
  std::vector<double> d(p.y_m.size());
  for (size_t i = 0; i < d.size(); ++i) {
    const double slope = before.Slope(p.y_m[i]);
    d[i] = (p.z_m[i] - before.Z(p.y_m[i])) / std::sqrt(1 + slope * slope);
  }
  return d;
}

// The deepest wear one step of a life adds to any wheel, measured from its profiles: step n's
// profile against step n - 1's (step 0 holds the new profile's own points, so step 1 is
// measured from the new profile), normal to the surface worn, as the contact sees it (smoothed).
double DeepestStepWear(const Case& c, const LifeSample& s, size_t n) {
  double deepest = 0;
  for (int w = 0; w < 4; ++w) {
    const profile::Profile& was = n > 1 ? s.steps[n - 1].profiles[w] : c.wheel;
    const profile::SmoothProfile surface(was, c.geometry.smoothing);
    const profile::SmoothProfile before = OnWearGrid(c, was);
    const profile::Profile& now = s.steps[n].profiles[w];
    for (size_t i = 0; i < now.y_m.size(); ++i) {
      const double slope = surface.Slope(now.y_m[i]);
      deepest =
          std::max(deepest, (now.z_m[i] - before.Z(now.y_m[i])) / std::sqrt(1 + slope * slope));
    }
  }
  return deepest;
}

// Hyndman and Fan's type 7, worked by hand: on {1, 2, 3, 4} the 10 % point lies 0.3 of the way
// from 1 to 2; a quantile on a sample that did not reach its limit is absent.
TEST(Life, QuantileIsHyndmanFanType7) {
  EXPECT_DOUBLE_EQ(*Quantile({4, 1, 3, 2}, 0.1), 1.3);
  EXPECT_DOUBLE_EQ(*Quantile({4, 1, 3, 2}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(*Quantile({7}, 0.9), 7.0);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_DOUBLE_EQ(*Quantile({1, 2, inf}, 0.1), 1.2);
  EXPECT_FALSE(Quantile({1, 2, inf}, 0.9).has_value());
  EXPECT_FALSE(Quantile({}, 0.5).has_value());
}

// The nearest limit: the smallest margin among the limits set, negative once past one.
TEST(Life, NearestLimitIsTheSmallestMargin) {
  profile::WheelMeasures m;
  m.flange_height_m = 0.030;
  m.flange_thickness_m = 0.025;
  m.flange_slope_m = 0.009;
  m.hollow_m = 0.0005;
  WheelLimits l = En15313Limits();  // margins: Sh 6, Sd 3, qR 2.5, hollow 1.5 mm
  auto n = NearestLimit(l, m);
  ASSERT_TRUE(n.has_value());
  EXPECT_EQ(n->measure, "hollow");
  EXPECT_NEAR(n->margin_m, 0.0015, 1e-12);
  l.hollow_max_m = 0;  // off
  n = NearestLimit(l, m);
  EXPECT_EQ(n->measure, "qr");
  m.flange_thickness_m = 0.021;  // past Sd's 22 mm
  n = NearestLimit(l, m);
  EXPECT_EQ(n->measure, "sd");
  EXPECT_NEAR(n->margin_m, -0.001, 1e-12);
  EXPECT_FALSE(NearestLimit(WheelLimits{}, m).has_value());
}

// The AAR's vertical flange (Rule 41.A.1.b): a face worn vertical 1 in or more above the tread
// condemns; an upper bound like the flange height's, and on by default for AAR wheels only.
TEST(Life, AVerticalFlangeOneInchHighCondemnsAnAarWheel) {
  const double inch = 0.0254;
  profile::WheelMeasures m;
  m.flange_height_m = 1.2 * inch;
  m.flange_thickness_m = 1.2 * inch;
  m.vertical_flange_m = 0.9 * inch;
  const WheelLimits aar = AarLimits();
  EXPECT_DOUBLE_EQ(aar.vertical_flange_max_m, inch);
  EXPECT_EQ(En15313Limits().vertical_flange_max_m, 0.0);  // EN wheels: qR covers the flank
  auto n = NearestLimit(aar, m);  // margins: Sh 0.3 in, Sd 0.2625 in, vertical 0.1 in
  ASSERT_TRUE(n.has_value());
  EXPECT_EQ(n->measure, "vertical_flange");
  EXPECT_NEAR(n->margin_m, 0.1 * inch, 1e-12);
  m.vertical_flange_m = 1.0 * inch;  // "1 inch or more": reached
  EXPECT_NEAR(NearestLimit(aar, m)->margin_m, 0.0, 1e-12);
  LifeSettings s;
  s.limits.vertical_flange_max_m = 0.2;
  EXPECT_EQ(ValidateLife(s).value_or("").rfind("life.limits.vertical_flange_max_m: ", 0), 0u);
}

TEST(Life, BadSettingsNameTheField) {
  LifeSettings s;
  EXPECT_EQ(ValidateLife(s).value_or(""), "life.limits: must set at least one limit (got 0)");
  s.limits = En15313Limits();
  EXPECT_FALSE(ValidateLife(s).has_value());
  s.wear_step_m = 0;
  EXPECT_EQ(ValidateLife(s).value_or("").rfind("life.wear_step_m: ", 0), 0u);
  s.wear_step_m = 1e-4;
  s.samples = 0;
  EXPECT_EQ(ValidateLife(s).value_or("").rfind("life.samples: ", 0), 0u);
  s.samples = 1000;  // 1000 x 400 steps: more runs than one life may take
  EXPECT_EQ(ValidateLife(s).value_or(""),
            "life.samples: times max_steps (times the operating cases) must be at most 200000 "
            "runs (got 400000)");
  s.samples = 1;
  s.limits.hollow_max_m = -1;
  EXPECT_EQ(ValidateLife(s).value_or("").rfind("life.limits.hollow_max_m: ", 0), 0u);
}

// An operating case's share must be positive, and its runs count towards the bound.
TEST(Life, OperatingCasesNeedPositiveSharesAndCountTowardsTheRuns) {
  LifeSettings s;
  s.limits = En15313Limits();
  const auto c = std::make_shared<const Case>(TangentCase(1.0));
  s.operating_cases = {{"empty", 1.0, c}, {"slow", 0.0, c}};
  EXPECT_EQ(ValidateLife(s).value_or(""),
            "life.operating_cases[1].share: must be positive (a share of the mileage) (got 0)");
  s.operating_cases[1].share = 2.0;
  s.samples = 300;  // 300 x 400 steps x 2 cases
  EXPECT_EQ(ValidateLife(s).value_or("").rfind("life.samples: times max_steps (times the "
                                               "operating cases) must be at most 200000 runs",
                                               0),
            0u);
}

// One operating case is the case itself, whatever its share: the same life to the bit.
TEST(Life, OneOperatingCaseIsTheCaseAlone) {
  const Case c = TangentCase(1.0);
  LifeSettings s = ShortLife(c, 2e-4);
  s.target_distance_m = 1000e3;
  const LifeResult alone = RunLife(c, s);
  s.operating_cases = {{"all", 3.7, std::make_shared<const Case>(c)}};
  const LifeResult one = RunLife(c, s);
  ASSERT_EQ(one.samples[0].steps.size(), alone.samples[0].steps.size());
  for (size_t k = 0; k < alone.samples[0].steps.size(); ++k) {
    EXPECT_EQ(one.samples[0].steps[k].distance_m, alone.samples[0].steps[k].distance_m);
    EXPECT_EQ(one.samples[0].steps[k].profiles[1].z_m, alone.samples[0].steps[k].profiles[1].z_m);
  }
}

// A mix wears at its shares' mean: its first step's rates per km are the shares' mean of the
// cases' own (each run alone, as independent references), and its first step's length is the
// wear step over the deepest mean rate per metre along any wheel's profile.
TEST(Life, AMixWearsAtItsSharesMeanRate) {
  Case a = TangentCase(1.0);
  Case b = a;
  b.vehicle.speed_m_per_s = 15.0;
  b.vehicle.friction_coefficient = 0.3;
  LifeSettings s = ShortLife(a, 1e-4);
  s.max_steps = 1;
  s.target_distance_m = 1e9;  // beyond the first step
  s.tolerance_m = 1e-2;       // the first step accepted as it is
  s.operating_cases = {{"fast", 1.0, std::make_shared<const Case>(a)},
                       {"slow", 3.0, std::make_shared<const Case>(b)}};
  const LifeResult mix = RunLife(a, s);
  ASSERT_EQ(mix.samples[0].steps.size(), 2u) << mix.reason;
  EXPECT_EQ(mix.samples[0].runs, 4);  // two cases, two steps' runs

  // The references: each case run alone on the new profiles, held (as a life runs them).
  auto held = [](Case x) {
    x.wear.update_threshold_m3 = std::numeric_limits<double>::infinity();
    x.wear.distance_amplification = 1.0;
    return RunCase(x);
  };
  const CaseResult ra = held(a), rb = held(b);
  for (int w = 0; w < 4; ++w) {
    for (int k = 0; k < wear::kWearLawCount; ++k) {
      const double expected = 0.25 * ra.wheels[w].laws[k].volume_mm3_per_km +
                              0.75 * rb.wheels[w].laws[k].volume_mm3_per_km;
      EXPECT_NEAR(mix.samples[0].steps[0].wheels[w].volume_mm3_per_km[k], expected,
                  1e-12 * std::abs(expected))
          << w << " " << k;
    }
  }
  // The mix's step is as long as its deepest wear, as the profiles show it, takes to reach the
  // wear step (to the update's volume correction, well under 1 %).
  EXPECT_NEAR(DeepestStepWear(a, mix.samples[0], 1), 1e-4, 1e-6);
}

// The short life at 0.1 mm steps that several tests read, run once.
const LifeResult& ShortTangentLife() {
  static const LifeResult life = [] {
    const Case c = TangentCase(2.0);
    return RunLife(c, ShortLife(c, 1e-4));
  }();
  return life;
}

// The wear step bounds what a step takes off any wheel, measured from the profiles themselves
// (the depth an update applies, after its smoothing), and the first step reaches it: the
// step's length follows from the smoothed depth, not from the unsmoothed peak of a patch that
// dwells in one place.
TEST(Life, EachStepWearsAtMostTheWearStep) {
  const Case c = TangentCase(2.0);
  const LifeResult& r = ShortTangentLife();
  ASSERT_TRUE(r.completed()) << r.reason;
  const LifeSample& s = r.samples[0];
  ASSERT_GE(s.steps.size(), 4u);
  EXPECT_NEAR(DeepestStepWear(c, s, 1), 1e-4, 1e-6);
  for (size_t n = 1; n < s.steps.size(); ++n) {
    EXPECT_LE(DeepestStepWear(c, s, n), 1.01e-4) << "step " << n;
    EXPECT_GT(DeepestStepWear(c, s, n), 0.0) << "step " << n;
  }
}

// The volume taken off each wheel across the steps (the wear rates times the distance, as
// booked) equals the volume between its new and its last profile, integrated around the
// circumference (2 pi r dz dy): the updates neither lose nor make material.
TEST(Life, RemovedVolumeEqualsComputedVolume) {
  const Case c = TangentCase(2.0);
  const LifeResult& r = ShortTangentLife();
  ASSERT_TRUE(r.completed()) << r.reason;
  const LifeSample& s = r.samples[0];
  ASSERT_GE(s.steps.size(), 4u);
  for (int w = 0; w < 4; ++w) {
    const profile::Profile& last = s.steps.back().profiles[w];
    const profile::SmoothProfile before = OnWearGrid(c, c.wheel);
    const double r0 = NominalRadiusM(c, w);
    const double z_taping = before.Z(0.0);
    double between = 0;
    for (size_t i = 0; i + 1 < last.y_m.size(); ++i) {
      const double y = last.y_m[i];
      const double dy = last.y_m[i + 1] - y;
      const double radius = r0 - (before.Z(y) - z_taping);
      between += 2 * std::numbers::pi * radius * (last.z_m[i] - before.Z(y)) * dy;
    }
    const double booked = s.steps.back().wheels[w].volume_m3;
    ASSERT_GT(booked, 0.0) << w;
    EXPECT_NEAR(between / booked, 1.0, 0.01) << "wheel " << w;
  }
}

// Halving the wear step moves the distance to the limit by less than the error the coarser
// life reports (its global error estimate), and the reported error roughly halves with it
// (Euler's steps are first order).
TEST(Life, HalvingTheWearStepStaysWithinTheReportedError) {
  const Case c = TangentCase(2.0);
  const LifeResult& coarse = ShortTangentLife();
  const LifeResult fine = RunLife(c, ShortLife(c, 5e-5));
  const KmToLimit& a = coarse.samples[0].wheels[vehicle::kRightFront];
  const KmToLimit& b = fine.samples[0].wheels[vehicle::kRightFront];
  ASSERT_TRUE(a.reached && b.reached);
  EXPECT_EQ(a.governing, "sd");
  EXPECT_GT(a.error_m, 0.0);
  EXPECT_LT(std::abs(a.distance_m - b.distance_m), a.error_m);
  EXPECT_LT(b.error_m, a.error_m);
}

// A wheel that has reached its limit is held as it was at the step that crossed it (due for
// re-profiling, it neither wears on nor sets the step), while the other wheels wear on.
TEST(Life, AWheelAtItsLimitIsHeldWhileTheOthersWearOn) {
  const Case c = TangentCase(2.0);
  LifeSettings s = ShortLife(c, 1e-4);
  s.target_distance_m = 30000e3;  // well past the right front wheel's limit
  const LifeResult r = RunLife(c, s);
  ASSERT_TRUE(r.completed()) << r.reason;
  const LifeSample& life = r.samples[0];
  const KmToLimit& rf = life.wheels[vehicle::kRightFront];
  ASSERT_TRUE(rf.reached);
  size_t at = 0;  // the step that crossed the limit
  while (at < life.steps.size() && life.steps[at].distance_m < rf.distance_m) ++at;
  ASSERT_LT(at + 2, life.steps.size()) << "too few steps after the limit";
  for (size_t n = at + 1; n < life.steps.size(); ++n) {
    EXPECT_EQ(life.steps[n].profiles[vehicle::kRightFront].z_m,
              life.steps[at].profiles[vehicle::kRightFront].z_m)
        << "step " << n;
    EXPECT_EQ(life.steps[n].wheels[vehicle::kRightFront].volume_m3,
              life.steps[at].wheels[vehicle::kRightFront].volume_m3);
  }
  for (const int w : {vehicle::kLeftFront, vehicle::kLeftRear, vehicle::kRightRear}) {
    if (life.wheels[w].reached) continue;
    EXPECT_GT(life.steps.back().wheels[w].volume_m3, life.steps[at].wheels[w].volume_m3) << w;
  }
}

// No ridge narrower than the contact patch grows: the wear depth of every step's profile (the
// profile less the new one, normal to the surface) curves along the surface no more than a
// cosine dip of the smoothing's shortest wavelength (4 mm) as deep as the deepest wear,
// (2 pi / 4 mm)^2 depth / 2.
TEST(Life, WornProfilesStaySmooth) {
  const Case c = TangentCase(2.0);
  const LifeResult& r = ShortTangentLife();
  const profile::SmoothProfile before = OnWearGrid(c, c.wheel);
  double worst = 0;
  const auto& steps = r.samples[0].steps;
  ASSERT_GE(steps.size(), 4u);
  for (size_t n = 1; n < steps.size(); ++n) {  // step 0 holds the new profile's own points
    for (const profile::Profile& p : steps[n].profiles) {
      const std::vector<double> d = NormalWearDepth(c, p);
      double deepest = 0;
      for (const double x : d) deepest = std::max(deepest, x);
      if (!(deepest > 0)) continue;
      const double h = p.y_m[1] - p.y_m[0];
      const double k = 2 * std::numbers::pi / 4e-3;
      for (size_t i = 1; i + 1 < d.size(); ++i) {
        // Along the surface's arc length s: d2/ds2 = d2/dy2 / (1 + z'^2).
        const double slope = before.Slope(p.y_m[i]);
        const double curvature =
            std::abs(d[i - 1] - 2 * d[i] + d[i + 1]) / (h * h) / (1 + slope * slope);
        worst = std::max(worst, curvature / (0.5 * k * k * deepest));
      }
    }
  }
  EXPECT_GT(worst, 0.0);
  EXPECT_LT(worst, 1.0);
}

// The tightest hollow any of `worn` (profiles on the wear grid of case `c`) bends away from its
// rail, where it has worn more than 0.05 mm, checked against the rail head's sharpest radius
// (within 2 %: the grid's noise the update allows, and a hollow at the bound tightens slowly on
// where the wear stays centred in it, 0.1 % a step in the life below) or the new profile's own
// there. Returns the tightest radius where the new profile was opener than the corner, and the
// deepest wear.
struct Hollows {
  double tightest_m = 1, deepest_m = 0;
};
Hollows CheckHollows(const Case& c, const std::vector<const profile::Profile*>& worn) {
  const double corner_m = wear::SharpestHeadRadiusM(c.rail);
  const profile::SmoothProfile new_wheel = OnWearGrid(c, c.wheel);
  profile::Profile on_grid;
  for (size_t i = 0; i < new_wheel.grid_z().size(); ++i) on_grid.y_m.push_back(new_wheel.grid_y(i));
  on_grid.z_m = new_wheel.grid_z();
  const std::vector<double> k_new = profile::CircleCurvatures(on_grid, 1e-3);
  Hollows h;
  for (const profile::Profile* p : worn) {
    EXPECT_EQ(p->y_m.size(), k_new.size());
    if (p->y_m.size() != k_new.size()) return h;
    const std::vector<double> k = profile::CircleCurvatures(*p, 1e-3);
    for (size_t i = 0; i < k.size(); ++i) {
      const double depth = p->z_m[i] - on_grid.z_m[i];
      h.deepest_m = std::max(h.deepest_m, depth);
      if (!(depth > 0.05e-3) || !(-k[i] > 0)) continue;
      EXPECT_LE(-k[i], 1.02 * std::max(1 / corner_m, -k_new[i]))
          << "y " << p->y_m[i] << ": a hollow of " << -1 / k[i] << " m";
      if (-k_new[i] < 1 / corner_m) h.tightest_m = std::min(h.tightest_m, -1 / k[i]);
    }
  }
  return h;
}

// The representative route's R600 (examples/life/): 40 m of tangent, a 40 m transition and
// 100 m of dry 600 m curve at 18 m/s.
Case R600Case() {
  Case c = TangentCase(0);
  c.vehicle.speed_m_per_s = 18;
  c.vehicle.friction_coefficient = 0.4;
  c.route.speed_m_per_s = 18;
  c.route.tread_friction = 0.4;
  c.route.flange_friction = 0.4;
  track::RouteSegment lead, curve;
  lead.length_m = 40;
  curve.length_m = 100;
  curve.radius_m = 600;
  curve.direction = track::CurveDirection::kLeft;
  curve.cant_m = 0.08;
  curve.transition_m = 40;
  c.route.segments = {lead, curve};
  c.dynamics.simulated_time_s = track::Route(c.route).run_time_s();
  return c;
}

// A rail head cannot wear a hollow into a wheel tighter than its own sharpest radius (a convex
// tool cuts no tighter one), and the update keeps to it (wear::WheelWear::Update). In a dry
// 600 m curve the leading outer wheel runs in two-point contact, its throat against the
// 132 RE's 3/8 in gauge corner; every step's worn profile of every wheel, wherever it has worn,
// bends away from the rail no tighter than that corner, or than its new profile did there.
// Smoothed over the patch alone, the same steps cut the throat into hollows and ridges of
// 1.5-3 mm within 6 steps (docs/model.md, "Worn profiles stay conformal").
TEST(Life, WornHollowsAreNoTighterThanTheRailHeadInACurve) {
  const Case c = R600Case();
  LifeSettings s;
  s.limits.sd_min_m = 0.001;  // far off: the steps stop the life
  s.wear_step_m = 2e-4;
  s.target_distance_m = 1e9;
  s.max_steps = 6;
  const LifeResult r = RunLife(c, s);
  ASSERT_EQ(r.samples[0].steps.size(), 7u) << r.reason;
  const double corner_m = wear::SharpestHeadRadiusM(c.rail);
  EXPECT_NEAR(corner_m, 0.375 * 0.0254, 0.05 * 0.375 * 0.0254);
  std::vector<const profile::Profile*> worn;
  for (size_t n = 1; n < r.samples[0].steps.size(); ++n) {
    for (const profile::Profile& p : r.samples[0].steps[n].profiles) worn.push_back(&p);
  }
  const Hollows h = CheckHollows(c, worn);
  EXPECT_GT(h.deepest_m, 0.5e-3);         // the throat wore
  EXPECT_LT(h.tightest_m, 2 * corner_m);  // and conformed towards the corner
}

// The same bound in a plain run with physical wear, its profiles updated within the run (the
// distance amplified 2e4 times: about 70 updates of the leading outer wheel, 0.85 mm deep):
// every snapshot of every wheel. Without the bound the throat's hollow reaches 7.6 mm.
TEST(Life, APlainRunsWornHollowsAreNoTighterThanTheRailHead) {
  Case c = R600Case();
  c.wear.distance_amplification = 2e4;
  const CaseResult r = RunCase(c);
  ASSERT_TRUE(r.completed()) << r.reason;
  EXPECT_GT(r.wheels[vehicle::kRightFront].profile_changes, 20);
  std::vector<const profile::Profile*> worn;
  for (const ProfileSnapshot& s : r.snapshots) {
    if (s.sequence > 0) worn.push_back(&s.profile);
  }
  const Hollows h = CheckHollows(c, worn);
  EXPECT_GT(h.deepest_m, 0.5e-3);
  EXPECT_LT(h.tightest_m, 2 * wear::SharpestHeadRadiusM(c.rail));
}

}  // namespace
}  // namespace wheelwear::simulation
