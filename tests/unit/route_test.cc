// The route's geometry and motion (sim/track/route.h) against closed forms: the heading of
// circles and clothoids, linear cant ramps, the speed profile of constant acceleration.
#include "sim/track/route.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/track/alignment.h"

namespace wheelwear::track {
namespace {

using ::testing::HasSubstr;

RouteSpec Line() {
  RouteSpec spec;
  spec.speed_m_per_s = 20;
  spec.segments = {
      {.length_m = 200},
      {.length_m = 500,
       .radius_m = 600,
       .direction = CurveDirection::kLeft,
       .cant_m = 0.06,
       .transition_m = 80},
      {.length_m = 300, .transition_m = 80},  // back to tangent over 80 m
      {.length_m = 400,
       .radius_m = 1000,
       .direction = CurveDirection::kRight,
       .cant_m = 0.03,
       .transition_m = 50,
       .speed_m_per_s = 15},
  };
  return spec;
}

// A circle of radius R turns the track by L / R over its length L; a clothoid from tangent to
// 1/R over T turns it by T / (2R) and has curvature u / (R T) at u into it (the definition of
// the clothoid, curvature linear in the length).
TEST(Route, HeadingOfCirclesAndClothoids) {
  const Route r(Line());
  EXPECT_EQ(r.CurvaturePerM(100), 0.0);
  EXPECT_NEAR(r.CurvaturePerM(200 + 40), 0.5 / 600, 1e-15);
  EXPECT_NEAR(r.CurvaturePerM(200 + 80), 1.0 / 600, 1e-15);
  EXPECT_NEAR(r.HeadingRad(200 + 80), 80.0 / (2 * 600), 1e-12);
  // The clothoid's heading is quadratic in u: u^2 / (2 R T).
  EXPECT_NEAR(r.HeadingRad(200 + 40), 40.0 * 40.0 / (2 * 600 * 80), 1e-12);
  const double after_curve = 80.0 / (2 * 600) + (500 - 80) / 600.0;
  EXPECT_NEAR(r.HeadingRad(700), after_curve, 1e-12);
  // Out of the curve over 80 m: another T / (2R), then straight.
  EXPECT_NEAR(r.HeadingRad(1000), after_curve + 80.0 / (2 * 600), 1e-12);
  EXPECT_EQ(r.CurvaturePerM(900), 0.0);
  // The right-hand curve turns the other way.
  EXPECT_NEAR(r.CurvaturePerM(1300), -1.0 / 1000, 1e-15);
  // Its heading's derivative is its curvature (a central difference, exact for quadratics).
  for (double s : {150.0, 230.0, 500.0, 740.0, 1020.0, 1200.0}) {
    const double h = 1e-3;
    EXPECT_NEAR((r.HeadingRad(s + h) - r.HeadingRad(s - h)) / (2 * h), r.CurvaturePerM(s), 1e-9)
        << s;
  }
}

// Cant ramps linearly over the transition; the roll is asin(cant / base), its sign the curve's
// direction (a left curve raises the right rail: the track plane rolls left side down).
TEST(Route, CantRampsLinearlyAndTakesTheCurvesSide) {
  const Route r(Line());
  EXPECT_NEAR(r.CantM(200 + 20), 0.06 * 20 / 80, 1e-12);
  EXPECT_NEAR(r.CantM(500), 0.06, 1e-12);
  EXPECT_NEAR(r.CantRollRad(500), -std::asin(0.06 / 1.5), 1e-15);
  EXPECT_NEAR(r.CantM(700 + 40), 0.03, 1e-12);  // half way down
  EXPECT_NEAR(r.CantM(1300), -0.03, 1e-12);     // the left rail raised
  EXPECT_GT(r.CantRollRad(1300), 0.0);
}

// A curve's gauge widening ramps with its cant over the transition and back; the route lists
// each widening once, 0 first.
TEST(Route, GaugeWideningRampsWithTheCant) {
  RouteSpec spec = Line();
  spec.segments[1].gauge_widening_m = 0.02;
  spec.segments[3].gauge_widening_m = 0.01;
  const Route r(spec);
  EXPECT_EQ(r.GaugeWideningM(100), 0.0);
  EXPECT_NEAR(r.GaugeWideningM(200 + 20), 0.02 * 20 / 80, 1e-15);
  EXPECT_EQ(r.GaugeWideningM(500), 0.02);
  EXPECT_NEAR(r.GaugeWideningM(700 + 40), 0.01, 1e-15);  // half way back to none
  EXPECT_EQ(r.GaugeWideningM(1000 + 25), 0.005);
  EXPECT_EQ(r.GaugeWideningsM(), (std::vector<double>{0.0, 0.01, 0.02}));
}

// The speed profile: each segment at its speed, reached at the route's acceleration (braking
// ahead of the slower segment), v^2 linear in the distance meanwhile; the motion in time is
// consistent with it (ds/dt = v, dv/dt = a).
TEST(Route, SpeedProfileHasConstantAccelerationBetweenSpeeds) {
  const Route r(Line());
  EXPECT_NEAR(r.SpeedAt(500), 20, 1e-12);
  EXPECT_NEAR(r.SpeedAt(1000), 15, 1e-9);  // at the slower segment's start already
  EXPECT_NEAR(r.SpeedAt(1300), 15, 1e-9);
  // Braking starts (20^2 - 15^2) / (2 a) before the boundary.
  const double braking_m = (20.0 * 20 - 15.0 * 15) / (2 * 0.3);
  EXPECT_NEAR(r.SpeedAt(1000 - braking_m - 1), 20, 1e-9);
  const double mid = 1000 - braking_m / 2;
  EXPECT_NEAR(r.SpeedAt(mid) * r.SpeedAt(mid), 0.5 * (20.0 * 20 + 15.0 * 15), 1e-6);
  // Time: 1000 - b m at 20 m/s, b m braking in (20 - 15) / a s, 400 m at 15 m/s.
  // (Within the 1 m grid of the profile: braking starts at a grid point.)
  EXPECT_NEAR(r.run_time_s(), (1000 - braking_m) / 20 + (20.0 - 15) / 0.3 + 400.0 / 15, 1e-4);
  double last_s = 0;
  for (double t = 0.5; t < r.run_time_s(); t += 0.5) {
    const Route::Motion m = r.MotionAt(t), before = r.MotionAt(t - 1e-4);
    EXPECT_NEAR((m.distance_m - before.distance_m) / 1e-4, m.speed_m_per_s, 2e-3) << t;
    EXPECT_NEAR(m.speed_m_per_s, r.SpeedAt(m.distance_m), 1e-9) << t;
    EXPECT_LE(std::abs(m.acceleration_m_per_s2), 0.3 + 1e-9);
    EXPECT_GT(m.distance_m, last_s);
    last_s = m.distance_m;
  }
  // Past the end it runs on at its last speed.
  EXPECT_NEAR(r.MotionAt(r.run_time_s() + 2).distance_m, 1400 + 30, 1e-6);
}

// Mirror images: a left curve's curvature, heading and roll are the right one's negated.
TEST(Route, LeftIsTheMirrorOfRight) {
  RouteSpec left = Line(), right = Line();
  for (auto& s : right.segments) {
    if (s.direction == CurveDirection::kLeft) {
      s.direction = CurveDirection::kRight;
    } else if (s.direction == CurveDirection::kRight) {
      s.direction = CurveDirection::kLeft;
    }
  }
  const Route a(left), b(right);
  for (double s = -10; s < 1500; s += 7.3) {
    EXPECT_EQ(a.CurvaturePerM(s), -b.CurvaturePerM(s));
    EXPECT_EQ(a.HeadingRad(s), -b.HeadingRad(s));
    EXPECT_EQ(a.CantRollRad(s), -b.CantRollRad(s));
  }
}

TEST(Route, FlangeAndTreadFrictionPerSegment) {
  RouteSpec spec = Line();
  spec.tread_friction = 0.45;
  spec.flange_friction = 0.45;
  spec.segments[1].flange_friction = 0.1;  // a lubricated curve
  const Route r(spec);
  EXPECT_EQ(r.FlangeFriction(500), 0.1);
  EXPECT_EQ(r.TreadFriction(500), 0.45);
  EXPECT_EQ(r.FlangeFriction(100), 0.45);
}

// Each bad field is named, with the reason and the value.
TEST(Route, ValidationNamesTheField) {
  auto error = [](auto change) {
    RouteSpec spec = Line();
    change(&spec);
    return ValidateRoute(spec).value_or("");
  };
  EXPECT_EQ(ValidateRoute(Line()), std::nullopt);
  EXPECT_THAT(error([](RouteSpec* s) { s->segments.clear(); }), HasSubstr("segments: a route"));
  EXPECT_EQ(error([](RouteSpec* s) { s->segments[1].radius_m = 10; }),
            "segments[1].radius_m: must be 0 (tangent) or 50 m to 1e6 m (got 10)");
  EXPECT_THAT(error([](RouteSpec* s) { s->segments[1].direction = CurveDirection::kTangent; }),
              HasSubstr("segments[1].direction: a curve turns left or right"));
  EXPECT_THAT(error([](RouteSpec* s) { s->segments[0].cant_m = 0.05; }),
              HasSubstr("segments[0].cant_m: tangent track has no outer rail"));
  EXPECT_THAT(error([](RouteSpec* s) { s->segments[3].transition_m = 500; }),
              HasSubstr("segments[3].transition_m: must be 0 to the segment's length_m"));
  EXPECT_THAT(error([](RouteSpec* s) { s->segments[2].length_m = std::nan(""); }),
              HasSubstr("segments[2].length_m: must be above 0"));
  EXPECT_THAT(error([](RouteSpec* s) { s->segments[3].flange_friction = 2; }),
              HasSubstr("segments[3].flange_friction"));
  EXPECT_EQ(error([](RouteSpec* s) { s->segments[1].gauge_widening_m = -0.001; }),
            "segments[1].gauge_widening_m: must be 0 to 0.035 m (got -0.001)");
  EXPECT_EQ(error([](RouteSpec* s) { s->segments[1].gauge_widening_m = 0.05; }),
            "segments[1].gauge_widening_m: must be 0 to 0.035 m (got 0.05)");
  // Positive but below 1 m/s: the run's substeps would grow as 1 / V (constants.h).
  EXPECT_EQ(error([](RouteSpec* s) { s->segments[2].speed_m_per_s = 0.5; }),
            "segments[2].speed_m_per_s: must be 0 (the default) or 1 to 100 m/s (got 0.5)");
  EXPECT_EQ(error([](RouteSpec* s) { s->speed_m_per_s = 1e-9; }),
            "speed_m_per_s: must be 1 to 100 m/s (got 1e-09)");
}

}  // namespace
}  // namespace wheelwear::track

namespace wheelwear::track {
namespace {

// A measured track's CSV: units from the header, comments, and every kind of bad row named by
// its line and column.
TEST(MeasuredTrack, CsvUnitsAndErrors) {
  MeasuredTrack m;
  ASSERT_EQ(ParseMeasuredTrackCsv("# recording car 7\ndistance_ft, lateral_in\n0, 0\n3.28084, 0.5\n"
                                  "6.56168, -1\n",
                                  &m),
            std::nullopt);
  ASSERT_EQ(m.distance_m.size(), 3u);
  EXPECT_NEAR(m.distance_m[1], 1.0, 1e-6);
  EXPECT_NEAR(m.lateral_m[1], 0.0127, 1e-12);
  EXPECT_NEAR(m.lateral_m[2], -0.0254, 1e-12);
  EXPECT_TRUE(m.gauge_m.empty());
  EXPECT_TRUE(m.cant_m.empty());
  // Gauge and cant, in any column order.
  ASSERT_EQ(ParseMeasuredTrackCsv("cant_in,distance_m,gauge_mm,lateral_mm\n1,0,1437.5,0\n"
                                  "-2,1,1440,0\n",
                                  &m),
            std::nullopt);
  EXPECT_EQ(m.gauge_m, (std::vector<double>{1.4375, 1.44}));
  EXPECT_NEAR(m.cant_m[0], 0.0254, 1e-15);
  EXPECT_NEAR(m.cant_m[1], -0.0508, 1e-15);
  auto error = [](const std::string& text) {
    MeasuredTrack x;
    return ParseMeasuredTrackCsv(text, &x).value_or("");
  };
  EXPECT_EQ(error("distance_m,lateral_mm\n0,0\n1,2\n1,3\n"),
            "line 4: distance_m: does not increase (got 1)");
  EXPECT_EQ(error("distance_m,lateral_mm\n0,0\n10,2\n"),
            "line 3: distance_m: leaves a gap of more than 5 m after the last sample (got 10)");
  EXPECT_EQ(error("distance_m,lateral_mm\n0,0\n1,250\n"),
            "line 3: lateral_mm: is beyond 0.1 m from the centre line (got 250)");
  EXPECT_EQ(error("distance_m,lateral_mm\n0,0\n1,x\n"), "line 3: lateral_mm: 'x' is not a number");
  EXPECT_THAT(error("s,y\n0,0\n"), HasSubstr("line 1: the header names no distance column"));
  EXPECT_EQ(error("distance_m,lateral_mm,gauge\n"),
            "line 1: gauge: give the unit as gauge_m, gauge_mm, gauge_in (or cant_...)");
  EXPECT_EQ(error("distance_m,lateral_mm,lateral_m\n"),
            "line 1: lateral_m: a second column of that quantity");
  EXPECT_EQ(error("distance_m,lateral_mm,gauge_mm\n0,0,1435\n1,0,3000\n"),
            "line 3: gauge_mm: is not a gauge of 0.5 to 2 m (got 3000)");
  EXPECT_EQ(error("distance_m,lateral_mm,cant_mm\n0,0,10\n1,0,-250\n"),
            "line 3: cant_mm: is beyond 0.2 m either way (got -250)");
  EXPECT_EQ(error("distance_m,lateral_mm,cant_mm\n0,0,\n"), "line 2: cant_mm: '' is not a number");
  EXPECT_EQ(error("distance_m,lateral_mm\n0,0,1\n"), "line 2: 3 columns, the header has 2");
  EXPECT_EQ(error("distance_m,lateral_mm\n0,0\n"), "fewer than 2 samples");
}

// Resampled, a smooth record is reproduced with its slope: a 20 m wave sampled every 0.25 m,
// against the closed form (the slopes by central differences: an error of O((k h)^2)).
TEST(MeasuredTrack, ResamplingReproducesASmoothRecordAndItsSlope) {
  constexpr double kPi = 3.14159265358979323846;
  const double k = 2 * kPi / 20.0, amp = 5e-3;
  MeasuredTrack m;
  for (double s = 0; s <= 200; s += 0.25) {
    m.distance_m.push_back(s);
    m.lateral_m.push_back(amp * std::sin(k * s));
  }
  const Alignment a(m, 0.0, -5, 190);
  for (double s = 3.1; s < 190; s += 7.7) {
    EXPECT_NEAR(a.LateralM(s), amp * std::sin(k * s), 3e-5 * amp) << s;
    EXPECT_NEAR(a.Slope(s), amp * k * std::cos(k * s), 2e-3 * amp * k) << s;
  }
  EXPECT_EQ(a.LateralM(-2), 0.0);  // before the record
  EXPECT_FALSE(a.has_gauge());
  EXPECT_FALSE(a.has_cant());
}

// A record's gauge and cant are linear between its samples and held beyond them, on the
// alignment's grid exactly where the samples fall on it.
TEST(MeasuredTrack, GaugeAndCantAreLinearBetweenSamples) {
  MeasuredTrack m;
  m.distance_m = {0, 2, 4.5};
  m.lateral_m = {0, 0, 0};
  m.gauge_m = {1.435, 1.445, 1.44};
  m.cant_m = {0, 0.02, 0.01};
  const Alignment a(m, 0.0, -5, 10);
  ASSERT_TRUE(a.has_gauge());
  ASSERT_TRUE(a.has_cant());
  EXPECT_EQ(a.GaugeM(-3), 1.435);
  EXPECT_NEAR(a.GaugeM(1), 1.440, 1e-12);
  EXPECT_NEAR(a.GaugeM(3.25), 1.4425, 1e-12);
  EXPECT_NEAR(a.GaugeM(3.27), 1.445 - 0.005 * 1.27 / 2.5, 1e-12);  // between grid points
  EXPECT_EQ(a.GaugeM(8), 1.44);
  EXPECT_NEAR(a.CantM(0.5), 0.005, 1e-12);
  EXPECT_EQ(a.CantM(9), 0.01);
  const auto [lo, hi] = a.GaugeRangeM(0.5, 3);
  EXPECT_NEAR(lo, 1.4375, 1e-12);
  EXPECT_EQ(hi, 1.445);
}

}  // namespace
}  // namespace wheelwear::track
