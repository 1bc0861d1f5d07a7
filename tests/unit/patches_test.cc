// Several contact patches per wheel (issue 17, part 2): the geometry's patches, the elastic
// approach that shares a wheel's load among them, the wheelset's equilibrium with all of them,
// and the half car running on them. References: Hertz's approach (Johnson, Contact Mechanics,
// 4.2) evaluated independently at the loads found, the closed form of two equal patches, and the
// wheelset's equilibrium summed from each patch's own wrench.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "sim/contact/hertz.h"
#include "sim/core/constants.h"
#include "sim/geometry/wheelset_geometry.h"
#include "sim/profile/builtin.h"
#include "sim/vehicle/half_car.h"
#include "sim/vehicle/wheel_rail_forces.h"

namespace wheelwear::vehicle {
namespace {

constexpr double kE = constants::kSteelYoungsModulus_pa, kNu = constants::kSteelPoissonRatio;

// The AAR 1:20 wheel on 132 RE rail, the thesis' pair, with its table.
struct Pair {
  Pair()
      : geometry(*profile::BuiltinProfile("aar-1in20"), *profile::BuiltinProfile("aar-1in20"),
                 *profile::BuiltinProfile("rail-132re"), *profile::BuiltinProfile("rail-132re"),
                 geometry::TrackSetup{}),
        table(geometry.CalcTable()) {}
  geometry::WheelsetGeometry geometry;
  geometry::ContactTable table;
};

const Pair& ThePair() {
  static const Pair* pair = new Pair;
  return *pair;
}

// A side's patches as the equilibrium takes them, with no creep forces: frames at roll `phi`,
// compliances from Hertz at 1 N.
int Patches(const geometry::SideLookup& side, bool left, double phi, PatchLoad* out) {
  for (int k = 0; k < side.count; ++k) {
    const geometry::PatchLookup& p = side.patches[static_cast<size_t>(k)];
    out[k].frame =
        MakeContactFrame({left, p.arm_m, p.rolling_radius_m, p.contact_angle_rad}, phi, 0.0);
    out[k].gap_m = p.gap_m;
    out[k].ridge_m = p.ridge_m;
    out[k].compliance_m_per_n23 =
        contact::CalcWheelRailHertz(p.rolling_radius_m, p.contact_angle_rad, p.wheel_radius_m,
                                    p.rail_radius_m, 1.0, kE, kNu)
            .patch.approach_m;
  }
  return side.count;
}

// Past its flange contact onset the left wheel touches on its tread and its flange at once: the
// table carries both patches, the flange's steep, the tread's nearly flat, well apart.
TEST(Patches, TheTableCarriesTreadAndFlangeAtOnce) {
  const Pair& pair = ThePair();
  const double onset = *pair.table.flange_contact_onset_left_m();
  int two_point_rows = 0;
  for (const geometry::GeometryRow& row : pair.table.rows()) {
    if (row.y_w_m < onset - 1e-3 || row.y_w_m > onset + 1e-3) continue;
    if (row.left.other_count == 0) continue;
    const double a0 = row.left.main.contact_angle_rad, a1 = row.left.others[0].contact_angle_rad;
    if (std::max(a0, a1) < constants::kFlangeContactAngle_rad || std::min(a0, a1) > 0.2) continue;
    ++two_point_rows;
    EXPECT_GE(std::abs(row.left.main.wheel_y_m - row.left.others[0].wheel_y_m), 2e-3);
    EXPECT_GE(row.left.others[0].gap_m, 0.0);
    EXPECT_LT(row.left.others[0].gap_m, geometry::GeometryOptions{}.patch_gap_m);
    EXPECT_EQ(row.left.dropped, 0);
  }
  EXPECT_GE(two_point_rows, 2) << "onset " << onset;
  // A lookup at a row gives that row's patches, and at most the beginning of a fade: a patch of
  // the neighbouring row at the search's gap limit.
  const double fade = geometry::GeometryOptions{}.patch_gap_m;
  for (const geometry::GeometryRow& row : pair.table.rows()) {
    const geometry::GeometryLookup g = pair.table.Lookup(row.y_w_m);
    ASSERT_GE(g.left.count, 1 + row.left.other_count) << row.y_w_m;
    EXPECT_NEAR(g.left.main().wheel_y_m, row.left.main.wheel_y_m, 1e-9);
    int matched = 0;
    for (int j = 0; j < g.left.count; ++j) {
      const geometry::PatchLookup& p = g.left.patches[static_cast<size_t>(j)];
      bool found = std::abs(p.wheel_y_m - row.left.main.wheel_y_m) < 1e-9 && p.gap_m < 1e-9;
      for (int k = 0; k < row.left.other_count; ++k) {
        const geometry::ContactPoint& o = row.left.others[static_cast<size_t>(k)];
        found = found ||
                (std::abs(p.wheel_y_m - o.wheel_y_m) < 1e-9 && std::abs(p.gap_m - o.gap_m) < 1e-9);
      }
      if (found) {
        ++matched;
      } else {
        EXPECT_GT(p.gap_m, 0.999 * fade) << row.y_w_m;
      }
    }
    EXPECT_EQ(matched, 1 + row.left.other_count) << row.y_w_m;
  }
}

// Two patches alike but for their gap g: N = k d^(3/2) and k (d - g)^(3/2) at one approach d.
TEST(Patches, TwoEqualPatchesShareByTheClosedForm) {
  PatchLoad p[2];
  p[0].compliance_m_per_n23 = p[1].compliance_m_per_n23 = 4e-8;  // m / N^(2/3)
  for (const double g : {0.0, 1e-5, 5e-5}) {
    p[1].gap_m = g;
    double n[2];
    SplitWheelLoad(p, 2, 60e3, n);
    EXPECT_NEAR(n[0] + n[1], 60e3, 1e-8);
    const double d0 = 4e-8 * std::cbrt(n[0] * n[0]), d1 = 4e-8 * std::cbrt(n[1] * n[1]);
    EXPECT_NEAR(d0 - d1, g, 1e-13) << g;
    if (g == 0) {
      EXPECT_NEAR(n[0], n[1], 1e-8);
    }
  }
  // A gap beyond the approach the closest patch alone makes: that patch carries everything.
  p[1].gap_m = 1e-3;
  double n[2];
  SplitWheelLoad(p, 2, 60e3, n);
  EXPECT_EQ(n[1], 0.0);
  EXPECT_EQ(n[0], 60e3);
}

// A patch separated from the closest by a ridge is its own while the approach stays below the
// ridge's top, and joined to the closest (carrying nothing itself) once the load's approach
// closes it.
TEST(Patches, ARidgeTheApproachClosesJoinsThePatches) {
  PatchLoad p[2];
  p[0].compliance_m_per_n23 = p[1].compliance_m_per_n23 = 4e-8;
  p[1].gap_m = 5e-6;
  p[1].ridge_m = 2.5e-5;  // the top at 3e-5 m
  // Alone, the closest patch's approach c N^(2/3) is 6.3e-6 m at 2 kN (past the gap, below the
  // top) and 6.1e-5 m at 60 kN (past the top).
  double light[2], heavy[2];
  SplitWheelLoad(p, 2, 2e3, light);
  SplitWheelLoad(p, 2, 60e3, heavy);
  EXPECT_GT(light[1], 0.0);
  EXPECT_NEAR(light[0] + light[1], 2e3, 1e-9);
  EXPECT_EQ(heavy[1], 0.0);
  EXPECT_NEAR(heavy[0], 60e3, 1e-9);
}

// With one patch a wheel, the patches' equilibrium is the wheels' one, to the bit.
TEST(Patches, OnePatchPerWheelIsTheWheelsEquilibrium) {
  PatchLoad l, r;
  l.frame = MakeContactFrame({true, 0.72, 0.42, 0.9}, 0.004, 0.002);
  r.frame = MakeContactFrame({false, 0.71, 0.41, 0.03}, 0.004, 0.002);
  l.per_newton = {1, 0.1, 0.25, 0.002};
  r.per_newton = {1, -0.05, -0.1, 0.0};
  double nl, nr;
  EquilibriumPatchLoads(&l, 1, &r, 1, 90e3, 2e3, &nl, &nr);
  const auto [el, er] =
      EquilibriumNormalLoads(l.frame, r.frame, l.per_newton, r.per_newton, 90e3, 2e3);
  EXPECT_EQ(nl, el);
  EXPECT_EQ(nr, er);
}

// In two-point contact every patch's approach, from Hertz at its own load (computed here afresh,
// not from the compliance the split used), plus its gap, is the wheel's one vertical approach;
// and the patches' wrenches, summed, hold the wheelset in vertical and roll equilibrium.
TEST(Patches, TwoPointLoadsShareOneApproachAndHoldTheWheelset) {
  const Pair& pair = ThePair();
  const double onset = *pair.table.flange_contact_onset_left_m();
  int checked = 0;
  for (double y = onset - 5e-4; y < onset + 5e-4; y += 1.7e-5) {
    const geometry::GeometryLookup g = pair.table.Lookup(y);
    PatchLoad left[geometry::kMaxPatches], right[geometry::kMaxPatches];
    const int nl = Patches(g.left, true, g.roll_rad, left);
    const int nr = Patches(g.right, false, g.roll_rad, right);
    double loads_l[geometry::kMaxPatches], loads_r[geometry::kMaxPatches];
    const double w = 90e3, m = 1.5e3;
    EquilibriumPatchLoads(left, nl, right, nr, w, m, loads_l, loads_r);
    Wrench sum;
    for (int side = 0; side < 2; ++side) {
      for (int k = 0; k < (side == 0 ? nl : nr); ++k) {
        const PatchLoad& p = side == 0 ? left[k] : right[k];
        const Wrench x = ContactWrench(p.frame, {side == 0 ? loads_l[k] : loads_r[k], 0, 0, 0});
        sum.force_n += x.force_n;
        sum.moment_n_m += x.moment_n_m;
      }
    }
    EXPECT_NEAR(sum.force_n.z(), w, 1e-6 * w) << y;
    EXPECT_NEAR(sum.moment_n_m.x(), -m, 1e-6 * w) << y;
    int loaded = 0;
    double approach = -1;
    for (int k = 0; k < nl; ++k) {
      if (!(loads_l[k] > 0)) continue;
      ++loaded;
      const geometry::PatchLookup& p = g.left.patches[static_cast<size_t>(k)];
      const contact::HertzResult h =
          contact::CalcWheelRailHertz(p.rolling_radius_m, p.contact_angle_rad, p.wheel_radius_m,
                                      p.rail_radius_m, loads_l[k], kE, kNu);
      ASSERT_TRUE(h.ok());
      const double vertical =
          h.patch.approach_m / std::cos(left[k].frame.plane_angle_rad) + p.gap_m;
      if (approach < 0) approach = vertical;
      EXPECT_NEAR(vertical, approach, 1e-9 * approach + 1e-12) << y << " patch " << k;
    }
    if (loaded == 2) ++checked;
  }
  // Both patches loaded over a stretch of shifts, not only at one.
  EXPECT_GE(checked, 2);
  std::printf("both patches loaded at %d of 59 shifts 17 um apart\n", checked);
}

// The load moves from tread to flange continuously as the wheelset shifts across the onset: no
// step larger than a small part of the load between shifts 2 um apart, and the flange's share
// goes from nothing to nearly all.
TEST(Patches, TheLoadMovesOntoTheFlangeContinuously) {
  const Pair& pair = ThePair();
  const double onset = *pair.table.flange_contact_onset_left_m();
  double last_flange = -1, first = -1, final_share = 0, max_step = 0;
  for (double y = onset - 1e-3; y <= onset + 1e-3; y += 2e-6) {
    const geometry::GeometryLookup g = pair.table.Lookup(y);
    PatchLoad left[geometry::kMaxPatches], right[geometry::kMaxPatches];
    const int nl = Patches(g.left, true, g.roll_rad, left);
    const int nr = Patches(g.right, false, g.roll_rad, right);
    double loads_l[geometry::kMaxPatches], loads_r[geometry::kMaxPatches];
    EquilibriumPatchLoads(left, nl, right, nr, 90e3, 0, loads_l, loads_r);
    double flange = 0, total = 0;
    for (int k = 0; k < nl; ++k) {
      total += loads_l[k];
      if (g.left.patches[static_cast<size_t>(k)].contact_angle_rad >
          constants::kFlangeContactAngle_rad)
        flange += loads_l[k];
    }
    const double share = flange / total;
    if (first < 0) first = share;
    if (last_flange >= 0) max_step = std::max(max_step, std::abs(share - last_flange));
    last_flange = share;
    final_share = share;
  }
  EXPECT_EQ(first, 0.0);
  EXPECT_GT(final_share, 0.9);
  EXPECT_LT(max_step, 0.1);
  std::printf("flange share 0 -> %.3f, largest step %.4f per 2 um\n", final_share, max_step);
}

}  // namespace
}  // namespace wheelwear::vehicle
