#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include <gtest/gtest.h>

#include "sim/contact/hertz.h"

namespace wheelwear::contact {
namespace {

constexpr double kPi = std::numbers::pi;

// Two spheres: a^3 = 3 N R / (4 E*), R = R1 R2 / (R1 + R2), delta = a^2 / R, p0 = 3 N/(2 pi a^2)
// (Johnson, Contact Mechanics, 1985, eq. 4.22-4.24).
TEST(Hertz, TwoSpheresMatchTheClosedForm) {
  const double r1 = 0.05, r2 = 0.2, n = 1000.0;
  const double e_star = EffectiveModulus(210e9, 0.3, 70e9, 0.33);
  const double r = r1 * r2 / (r1 + r2);
  const HertzResult h =
      CalcHertzFromCurvatures(0.5 * (1 / r1 + 1 / r2), 0.5 * (1 / r1 + 1 / r2), n, e_star);
  ASSERT_TRUE(h.ok());
  const double a = std::cbrt(3 * n * r / (4 * e_star));
  EXPECT_NEAR(h.patch.a_m / a, 1.0, 1e-12);
  EXPECT_NEAR(h.patch.b_m / a, 1.0, 1e-12);
  EXPECT_NEAR(h.patch.approach_m / (a * a / r), 1.0, 1e-12);
  EXPECT_NEAR(h.patch.p0_pa / (3 * n / (2 * kPi * a * a)), 1.0, 1e-12);
}

// Crossed cylinders of equal radius R touch like a sphere of radius R on a flat (Johnson 1985,
// section 4.2(b)). As a wheel of rolling radius R, straight in its profile, on a rail head of
// transverse radius R, this checks the wheel/rail mapping of the curvatures too.
TEST(Hertz, CrossedCylindersOfEqualRadiusGiveACircle) {
  const double r = 0.3, n = 50e3, e = 206.8e9, nu = 0.3;
  const HertzResult h =
      CalcWheelRailHertz(r, 0.0, std::numeric_limits<double>::infinity(), r, n, e, nu);
  ASSERT_TRUE(h.ok());
  const double e_star = e / (2 * (1 - nu * nu));
  const double a = std::cbrt(3 * n * r / (4 * e_star));
  EXPECT_NEAR(h.patch.a_m / a, 1.0, 1e-12);
  EXPECT_NEAR(h.patch.b_m / a, 1.0, 1e-12);
}

// The coefficients m, n and the axis ratio g against the exact table of docs/references.md
// section 2 [A] (printed to 4 significant digits), with cos(theta) = |B - A| / (A + B).
TEST(Hertz, ShapeCoefficientsMatchThePublishedTable) {
  struct Row {
    double theta_deg, g, m, n;
  };
  const Row rows[] = {
      {10, 0.0470, 6.612, 0.3110}, {20, 0.1080, 3.816, 0.4121}, {30, 0.1806, 2.731, 0.4931},
      {40, 0.2656, 2.136, 0.5673}, {50, 0.3652, 1.754, 0.6407}, {60, 0.4826, 1.486, 0.7171},
      {70, 0.6225, 1.285, 0.7999}, {80, 0.7915, 1.128, 0.8927}, {90, 1.0, 1.0, 1.0}};
  for (const Row& row : rows) {
    const double c = std::cos(row.theta_deg * kPi / 180.0);
    const HertzShape s = CalcHertzShape((1 + c) / (1 - c));
    // Half a unit of the last printed digit, plus rounding of theta's cosine.
    EXPECT_NEAR(s.g, row.g, 0.6e-4) << "theta " << row.theta_deg;
    EXPECT_NEAR(s.m, row.m, 0.6e-3) << "theta " << row.theta_deg;
    EXPECT_NEAR(s.n, row.n, 0.6e-4) << "theta " << row.theta_deg;
  }
}

// theta = 60 deg is B/A = 3 exactly (docs/references.md section 2).
TEST(Hertz, SixtyDegreesIsARatioOfThree) { EXPECT_NEAR(CalcHertzShape(3.0).g, 0.4826, 0.6e-4); }

// The two solved wheel/rail cases of docs/references.md section 2 [A]: G = 82 GPa, nu = 0.28,
// E* = 113,889 N/mm^2, N = 82 kN; curvatures printed to 4 digits, so the axes are checked to 0.1%.
TEST(Hertz, SolvedCasesFromCurvatures) {
  const double e_star = 113889e6;
  {
    const HertzResult h = CalcHertzFromCurvatures(0.8464, 2.406, 82e3, e_star);
    ASSERT_TRUE(h.ok());
    EXPECT_NEAR(h.patch.a_m / 8.000e-3, 1.0, 1e-3);
    EXPECT_NEAR(h.patch.b_m / 4.000e-3, 1.0, 1e-3);
    EXPECT_NEAR(h.patch.approach_m / 0.09266e-3, 1.0, 2e-3);
    EXPECT_NEAR(h.patch.p0_pa / 1223e6, 1.0, 2e-3);
  }
  {
    const HertzResult h = CalcHertzFromCurvatures(1.041, 0.08799, 82e3, e_star);
    ASSERT_TRUE(h.ok());
    EXPECT_NEAR(h.patch.a_m / 4.000e-3, 1.0, 1e-3);
    EXPECT_NEAR(h.patch.b_m / 20.00e-3, 1.0, 1e-3);
    EXPECT_NEAR(h.patch.approach_m / 0.0518e-3, 1.0, 2e-3);
    EXPECT_NEAR(h.patch.p0_pa / 489.4e6, 1.0, 2e-3);
  }
}

// Over the whole range the profiles can give (a/b from 1/20 to 20 and beyond), the solution must
// satisfy Hertz's load relation N = (2 pi / 3) a b^2 E* (A + B) / E(e) (docs/references.md).
TEST(Hertz, LoadRelationHoldsFromOneTwentiethToTwenty) {
  const double e_star = 1.1e11, n = 60e3;
  for (double log_ratio = -7.0; log_ratio <= 7.0; log_ratio += 0.25) {
    const double a_curv = 1.0, b_curv = std::exp(log_ratio);
    const HertzResult h = CalcHertzFromCurvatures(a_curv, b_curv, n, e_star);
    ASSERT_TRUE(h.ok());
    const double major = std::max(h.patch.a_m, h.patch.b_m);
    const double minor = std::min(h.patch.a_m, h.patch.b_m);
    const double e = std::sqrt(1 - std::pow(minor / major, 2));
    const double load =
        2 * kPi / 3 * major * minor * minor * e_star * (a_curv + b_curv) / std::comp_ellint_2(e);
    EXPECT_NEAR(load / n, 1.0, 1e-9) << "B/A = " << b_curv;
    // The longer axis lies along the smaller curvature.
    EXPECT_EQ(h.patch.a_m > h.patch.b_m, a_curv < b_curv) << "B/A = " << b_curv;
  }
  // a/b of 1/20 and of 20 are reached within that range.
  EXPECT_LT(CalcHertzShape(std::exp(7.0)).g, 1.0 / 20);
}

// The tabulated shape (CalcHertzShape) against the solved one at points between the table's
// nodes, from nearly a circle to past the table's end (solved there): its interpolation is
// within 1e-11 relative, far inside what the published table checks (about 1e-4). (Closer to
// the circle than a ratio of 1 + 1e-4 the solution itself loses digits, K - E cancelling.)
TEST(Hertz, TabulatedShapeEqualsTheSolvedOne) {
  double worst = 0, at = 0;
  for (double log_ratio = 1e-4; log_ratio < 13.0; log_ratio = log_ratio * 1.01 + 1.3e-3) {
    const double ratio = std::exp(log_ratio);
    const HertzShape t = CalcHertzShape(ratio);
    const HertzShape s = SolveHertzShape(ratio);
    for (const auto& [a, b] : {std::pair{t.g, s.g}, std::pair{t.m, s.m}, std::pair{t.n, s.n},
                               std::pair{t.k_over_e, s.k_over_e}}) {
      if (std::abs(a / b - 1) > worst) {
        worst = std::abs(a / b - 1);
        at = log_ratio;
      }
    }
  }
  EXPECT_LT(worst, 1e-11) << "at ln ratio " << at;
  EXPECT_GT(CalcHertzShape(std::exp(13.0)).g, 0.0);
}

// Conformal or concave contact is a typed condition, never NaN (the thesis' program stopped here).
// Meusnier's theorem on the wheel, a surface of revolution: touching at contact angle delta, its
// curvature along the rolling direction is cos(delta) / r, not 1 / r. Here from the surface
// itself: a cone of radius R(y) = r - y tan(delta), the points (R sin t, y, -R cos t), its
// normal curvature along t at t = 0 by central differences (second fundamental form over the
// first). On a 70 deg flank the patch is then about a third longer than with 1 / r.
TEST(Hertz, WheelCurvatureAlongTheRollingDirectionIsMeusniers) {
  const double r = 0.42, delta = 70.0 * std::numbers::pi / 180.0, h = 1e-4;
  auto point = [&](double t, double y) {
    const double radius = r - y * std::tan(delta);
    return std::array<double, 3>{radius * std::sin(t), y, -radius * std::cos(t)};
  };
  const auto p0 = point(0, 0), pp = point(h, 0), pm = point(-h, 0), yp = point(0, h),
             ym = point(0, -h);
  double rt[3], rtt[3], ry[3];
  for (size_t i = 0; i < 3; ++i) {
    rt[i] = (pp[i] - pm[i]) / (2 * h);
    rtt[i] = (pp[i] - 2 * p0[i] + pm[i]) / (h * h);
    ry[i] = (yp[i] - ym[i]) / (2 * h);
  }
  // The outward unit normal, rt x ry normalised, and the curvature II(t, t) / I(t, t).
  double n[3] = {rt[1] * ry[2] - rt[2] * ry[1], rt[2] * ry[0] - rt[0] * ry[2],
                 rt[0] * ry[1] - rt[1] * ry[0]};
  const double norm = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  const double rt2 = rt[0] * rt[0] + rt[1] * rt[1] + rt[2] * rt[2];
  const double kappa = std::abs(rtt[0] * n[0] + rtt[1] * n[1] + rtt[2] * n[2]) / norm / rt2;
  ASSERT_NEAR(kappa * r / std::cos(delta), 1.0, 1e-6);
  const double e_star = EffectiveModulus(206.8e9, 0.3, 206.8e9, 0.3);
  const HertzResult wheel = CalcWheelRailHertz(r, delta, std::numeric_limits<double>::infinity(),
                                               0.013, 60e3, 206.8e9, 0.3);
  const HertzResult surface = CalcHertzFromCurvatures(0.5 * kappa, 0.5 / 0.013, 60e3, e_star);
  ASSERT_TRUE(wheel.ok());
  EXPECT_NEAR(wheel.patch.a_m / surface.patch.a_m, 1.0, 1e-5);
  EXPECT_NEAR(wheel.patch.b_m / surface.patch.b_m, 1.0, 1e-5);
  const HertzResult flat_rolling = CalcWheelRailHertz(
      r, 0.0, std::numeric_limits<double>::infinity(), 0.013, 60e3, 206.8e9, 0.3);
  EXPECT_GT(wheel.patch.a_m / flat_rolling.patch.a_m, 1.3);
}

TEST(Hertz, ConformalAndConcaveContactAreReportedNotComputed) {
  // Wheel hollow exactly as curved as the rail: B = 0.
  HertzResult h = CalcWheelRailHertz(0.42, 0.0, -0.3, 0.3, 50e3, 206.8e9, 0.3);
  EXPECT_EQ(h.condition, HertzCondition::kNonPositiveCurvature);
  // Wheel more curved than the rail: B < 0.
  h = CalcWheelRailHertz(0.42, 0.0, -0.2, 0.3, 50e3, 206.8e9, 0.3);
  EXPECT_EQ(h.condition, HertzCondition::kNonPositiveCurvature);
  EXPECT_FALSE(std::isnan(h.patch.a_m));
  // Nearly conformal but still convex: a long, finite ellipse.
  h = CalcWheelRailHertz(0.42, 0.0, -0.31, 0.3, 50e3, 206.8e9, 0.3);
  ASSERT_TRUE(h.ok());
  EXPECT_GT(h.patch.b_m, h.patch.a_m);
  EXPECT_TRUE(std::isfinite(h.patch.b_m));
}

TEST(Hertz, InvalidInputIsReported) {
  EXPECT_EQ(CalcHertzFromCurvatures(1, 1, 0, 1e11).condition, HertzCondition::kInvalidInput);
  EXPECT_EQ(
      CalcHertzFromCurvatures(1, std::numeric_limits<double>::quiet_NaN(), 1e3, 1e11).condition,
      HertzCondition::kInvalidInput);
  EXPECT_EQ(CalcWheelRailHertz(0, 0.0, 1, 1, 1e3, 2e11, 0.3).condition,
            HertzCondition::kInvalidInput);
  EXPECT_STRNE(Describe(HertzCondition::kNonPositiveCurvature), "ok");
}

}  // namespace
}  // namespace wheelwear::contact
