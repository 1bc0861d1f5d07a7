// FASTSIM corrected to Kalker's exact theory (sim/contact/exact_correction.h), against the
// exact theory itself: on cases that are not the table's nodes (the held-out reference table
// tests/data/exact_rolling/hertz_104.csv, a/b 0.5, 1, 2, 5 where the nodes are at
// 2^(k - 2.5)), at its nodes solved again, in the full-slip limit, under the symmetries of
// rolling, and with the local work consistent with the corrected totals.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/contact/evaluate.h"
#include "sim/contact/exact_correction.h"
#include "sim/contact/exact_rolling.h"
#include "sim/contact/fastsim.h"
#include "sim/contact/kalker.h"
#include "tests/support/test_data.h"
#include "tests/unit/exact_rolling_table.h"

namespace wheelwear::contact {
namespace {

double MuN(const FastsimInput& in) { return in.friction_coefficient * in.normal_force_n; }

// A steel patch (G = 80 GPa, nu = 0.3) with no creepage yet.
FastsimInput Patch(double a_m, double b_m, double normal_force_n, double mu) {
  return RollingCase(a_m, b_m, normal_force_n, mu, 80e9, 0.3);
}

FastsimInput Corrected(FastsimInput in, TractionBound bound = TractionBound::kParabolic) {
  in.bound = bound;
  in.correction = FastsimCorrection::kExact;
  return in;
}

// Issue 23's goal: against the exact theory, at worst 0.04 mu N and on average 0.01, with the
// default (parabolic) bound, on the 104 held-out cases; the elliptic bound and the dynamics'
// grids too (6 x 6, their default where the correction applies; 10 x 10 the thesis'). None of the
// cases is a node: the shapes lie halfway between nodes (in ln a/b).
TEST(ExactCorrection, MeetsTheGoalOnTheHeldOutCases) {
  const std::vector<ExactRollingRow> rows =
      ReadExactRollingTable(testing::DataFile("exact_rolling/hertz_104.csv"));
  ASSERT_EQ(rows.size(), 104u);
  for (TractionBound bound : {TractionBound::kParabolic, TractionBound::kElliptic}) {
    for (int grid : {6, 10, 20}) {
      const Fastsim fastsim(grid, grid);
      double worst = 0, sum = 0, worst_mz = 0;
      for (const ExactRollingRow& row : rows) {
        const FastsimTotals t = fastsim.CalcTotals(Corrected(row.in, bound));
        const double mu_n = MuN(row.in);
        const double e = std::hypot(t.fx_n - row.fx_n, t.fy_n - row.fy_n) / mu_n;
        worst = std::max(worst, e);
        sum += e;
        worst_mz = std::max(worst_mz, std::abs(t.mz_n_m - row.mz_n_m) /
                                          (mu_n * std::sqrt(row.in.a_m * row.in.b_m)));
      }
      const std::string name =
          std::string(bound == TractionBound::kParabolic ? "parabolic" : "elliptic") + "_" +
          std::to_string(grid);
      RecordProperty(name + "_worst", std::to_string(worst));
      RecordProperty(name + "_mean", std::to_string(sum / 104));
      RecordProperty(name + "_mz_worst", std::to_string(worst_mz));
      EXPECT_LE(worst, 0.04) << name;
      EXPECT_LE(sum / 104, 0.01) << name;
      EXPECT_LE(worst_mz, 0.04) << name;
    }
  }
}

// Against a published solution that is not ours: CONTACT's FASTSIM example, its first case's
// half-space solution (github.com/eve70a/CONTACT, examples/fastsim.inp and fastsim.ref_out,
// Apache 2.0): a = 8 mm, b = 4 mm, N = 82 kN, mu = 0.3, G = 82 GPa, nu = 0.28,
// eta = -6.25e-4, phi = 0.625 1/m; Fy = -0.6074 mu N, Mz = -48.21 N m. Corrected, Fy comes within
// 0.01 mu N and Mz within 4 % (measured -0.6117, -46.9); FASTSIM alone is 0.047 mu N and 23 % off
// (-0.6546, -37.2).
TEST(ExactCorrection, ComesCloseToContactsSpinCase) {
  const Fastsim fastsim(20, 20);
  FastsimInput in = Patch(8e-3, 4e-3, 82e3, 0.3);
  in.shear_modulus_pa = 82e9;
  in.poisson_ratio = 0.28;
  in.creep_y = -6.25e-4;
  in.spin_per_m = 0.625;
  const FastsimTotals corrected = fastsim.CalcTotals(Corrected(in));
  EXPECT_NEAR(corrected.fy_n / MuN(in), -0.6074, 0.01);
  EXPECT_NEAR(corrected.mz_n_m, -48.21, 0.04 * 48.21);
  const FastsimTotals alone = fastsim.CalcTotals(in);
  EXPECT_GT(std::abs(alone.fy_n / MuN(in) + 0.6074), 0.03);
  EXPECT_GT(std::abs(alone.mz_n_m + 48.21), 0.15 * 48.21);
}

// The compiled table is the solver's: three nodes (round shapes, where a solve is cheap; a
// partial-slip one with spin, a combined one, a near-full-slip one) solved again as
// `bench/contact_accuracy table` solved them, n = 16.
TEST(ExactCorrection, TableHoldsTheSolversNodes) {
  for (int level : {3, 6, 9}) {
    // a/b = 1.414, polar 60 / 120 / 150 deg, azimuth 30 / 45 / 75 deg.
    const CorrectionNode node{6, level, level == 3 ? 4 : level == 6 ? 8 : 10, level == 6 ? 3 : 2};
    const int index = NodeIndex(node);
    ASSERT_EQ(NodeOf(index).level, level);
    ASSERT_EQ(NodeOf(index).polar, node.polar);
    const FastsimInput in = NodeCase(node);
    const ExtrapolatedRolling r = SolveExactRollingExtrapolated(in, SquareGrid(in.a_m, in.b_m, 16));
    ASSERT_TRUE(r.converged);
    const NormalisedTotals& stored = ExactNodeTotals()[index];
    const double mu_n = MuN(in), c = std::sqrt(in.a_m * in.b_m);
    EXPECT_NEAR(r.totals.fx_n / mu_n, stored.fx, 1e-6) << level;
    EXPECT_NEAR(r.totals.fy_n / mu_n, stored.fy, 1e-6) << level;
    EXPECT_NEAR(r.totals.mz_n_m / (mu_n * c), stored.mz, 1e-6) << level;
  }
}

// At a node the corrected FASTSIM is the exact theory, on any grid, and on the node's mirror
// images (eta and phi reversed; xi reversed), which the symmetries fold back onto it.
TEST(ExactCorrection, IsTheExactTheoryAtEveryNodeAndItsMirrorImages) {
  const Fastsim fastsim(13, 9);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pick(0, kCorrectionNodes - 1);
  for (int k = 0; k < 200; ++k) {
    const int index = pick(rng);
    const FastsimInput node = NodeCase(NodeOf(index));
    const NormalisedTotals& exact = ExactNodeTotals()[index];
    const double mu_n = MuN(node), c = std::sqrt(node.a_m * node.b_m);
    for (int mirror = 0; mirror < 4; ++mirror) {
      FastsimInput in = Corrected(node);
      const double sx = (mirror & 1) ? -1.0 : 1.0, sy = (mirror & 2) ? -1.0 : 1.0;
      in.creep_x *= sx;
      in.creep_y *= sy;
      in.spin_per_m *= sy;
      const FastsimTotals t = fastsim.CalcTotals(in);
      EXPECT_NEAR(t.fx_n / mu_n, sx * exact.fx, 1e-9) << index << " " << mirror;
      EXPECT_NEAR(t.fy_n / mu_n, sy * exact.fy, 1e-9) << index << " " << mirror;
      EXPECT_NEAR(t.mz_n_m / (mu_n * c), sy * exact.mz, 1e-9) << index << " " << mirror;
    }
  }
}

// Beyond the held-out table's shapes, where flange patches are (a wheel's throat on a gauge
// corner: a/b about 30) and conformal tread patches (a/b below 0.1): at a/b = 16 and 0.06, each
// between two nodes, lateral creepage against spin and a combined case, the exact theory solved
// here on 60 x 10 (10 x 60) elements and twice as many, extrapolated. Corrected, within
// 0.01 mu N (measured 0.001-0.004); FASTSIM alone 0.02-0.08 off.
TEST(ExactCorrection, HoldsOnElongatedPatches) {
  const Fastsim fastsim(20, 20);
  for (double a_over_b : {16.0, 0.06}) {
    const double c = 6e-3, mu = 0.3, load = 80e3;
    FastsimInput in = Patch(c * std::sqrt(a_over_b), c / std::sqrt(a_over_b), load, mu);
    in.shear_modulus_pa = 82e9;
    const KalkerCoefficients k = CalcKalkerCoefficients(a_over_b, in.poisson_ratio);
    const double unit = 3 * mu * load / in.shear_modulus_pa;
    ExactRollingGrid grid;
    grid.nx = a_over_b > 1 ? 60 : 10;
    grid.ny = a_over_b > 1 ? 10 : 60;
    struct Normalised {
      double xi, eta, phi;
    };
    for (const Normalised& q : {Normalised{0, 0.5, -0.5}, Normalised{0.25, 0.5, -1}}) {
      in.creep_x = q.xi * unit / (c * c * k.c11);
      in.creep_y = q.eta * unit / (c * c * k.c22);
      in.spin_per_m = q.phi * unit / (c * c * c * k.c23);
      const ExtrapolatedRolling exact = SolveExactRollingExtrapolated(in, grid);
      ASSERT_TRUE(exact.converged) << a_over_b;
      const FastsimTotals corrected = fastsim.CalcTotals(Corrected(in));
      const FastsimTotals alone = fastsim.CalcTotals(in);
      auto error = [&](const FastsimTotals& t) {
        return std::hypot(t.fx_n - exact.totals.fx_n, t.fy_n - exact.totals.fy_n) / MuN(in);
      };
      EXPECT_LT(error(corrected), 0.01) << a_over_b << " " << q.phi;
      EXPECT_GT(error(alone), 0.015) << a_over_b << " " << q.phi;
    }
  }
}

// Full slip (Coulomb): every element slides opposite to its rigid slip, so without spin the
// force is mu N opposite to the creepage. FASTSIM with L1 != L2 turns it towards the stiffer
// direction; corrected, it is opposite to the creepage within 0.5 deg. a/b = 3, not a node.
TEST(ExactCorrection, FullSlipOpposesTheCreepage) {
  const Fastsim fastsim(20, 20);
  FastsimInput in = Patch(9e-3, 3e-3, 60e3, 0.4);
  for (double angle_deg : {15.0, 40.0, 70.0}) {
    const double angle = angle_deg * std::numbers::pi / 180;
    in.creep_x = 0.2 * std::cos(angle);
    in.creep_y = 0.2 * std::sin(angle);
    const FastsimTotals t = fastsim.CalcTotals(Corrected(in));
    EXPECT_NEAR(std::hypot(t.fx_n, t.fy_n) / MuN(in), 1.0, 2e-3) << angle_deg;
    EXPECT_NEAR(std::atan2(-t.fy_n, -t.fx_n), angle, 0.5 * std::numbers::pi / 180) << angle_deg;
  }
}

// At the validation's limit on a creepage (1e3) the contact is in full slip: mu N opposite to it.
TEST(ExactCorrection, TheLargestCreepageAllowedIsFullSlip) {
  const Fastsim fastsim(10, 10);
  FastsimInput in = Patch(6e-3, 4e-3, 60e3, 0.3);
  for (double creep : {kMaxCreepage, -kMaxCreepage}) {
    in.creep_x = creep;
    const FastsimTotals t = fastsim.CalcTotals(Corrected(in));
    EXPECT_NEAR(-t.fx_n / MuN(in), creep > 0 ? 1.0 : -1.0, 1e-3) << creep;
  }
}

// Creepages beyond it, whose normalised square overflows or which are infinite (the fuzzer reached
// them through a wheelset contact at a speed near zero), correct FASTSIM's full-slip totals as the
// limit does, or keep them; no infinite or NaN node index is converted to int (UBSan in the fuzz
// build).
TEST(ExactCorrection, CreepagesNearTheLargestDoubleStayFinite) {
  const Fastsim fastsim(10, 10);
  FastsimInput in = Patch(6e-3, 4e-3, 60e3, 0.3);
  in.creep_x = kMaxCreepage;
  const FastsimTotals full_slip = fastsim.CalcTotals(in);
  const ExactCorrection& correction = ExactCorrection::For(10, 10, TractionBound::kParabolic);
  const KalkerCoefficients k = CalcKalkerCoefficients(in.a_m / in.b_m, in.poisson_ratio);
  const FastsimTotals limit = correction.Corrected(full_slip, in, k);
  for (double creep : {1e160, std::numeric_limits<double>::infinity()}) {
    FastsimInput huge = in;
    huge.creep_x = creep;
    const FastsimTotals t = correction.Corrected(full_slip, huge, k);
    const double expected = std::isinf(creep) ? full_slip.fx_n : limit.fx_n;
    EXPECT_NEAR(t.fx_n / MuN(in), expected / MuN(in), 1e-4) << creep;
    EXPECT_TRUE(std::isfinite(t.fy_n) && std::isfinite(t.mz_n_m)) << creep;
  }
}

// A process keeps the last kKeptCorrections grids' corrections, so that requests over many grids
// cannot fill its memory; one dropped and made again corrects as it did, to the bit.
TEST(ExactCorrection, KeepsTheLastGridsAndMakesADroppedOneAgainAlike) {
  FastsimInput in = Corrected(Patch(6e-3, 4e-3, 60e3, 0.3));
  in.creep_x = 1e-3;
  in.creep_y = -5e-4;
  in.spin_per_m = 0.3;
  const FastsimTotals first = Fastsim(2, 3).CalcTotals(in);
  for (int n = 1; n <= kKeptCorrections + 2; ++n) {
    (void)Fastsim(n, 2).CalcTotals(in);  // n x 2 grids, cheap to correct
    EXPECT_LE(ExactCorrection::KeptCount(), kKeptCorrections) << n;
  }
  for (int n = 1; n <= 2; ++n) (void)Fastsim(n, 1).CalcTotals(in);  // the thread's own two
  const FastsimTotals again = Fastsim(2, 3).CalcTotals(in);
  EXPECT_EQ(again.fx_n, first.fx_n);
  EXPECT_EQ(again.fy_n, first.fy_n);
  EXPECT_EQ(again.mz_n_m, first.mz_n_m);
  EXPECT_EQ(ExactCorrection::KeptCount(), kKeptCorrections);
}

// The symmetries of rolling hold for the corrected totals off the nodes too.
TEST(ExactCorrection, KeepsTheSymmetriesOfRolling) {
  const Fastsim fastsim(20, 20);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 50; ++k) {
    FastsimInput in =
        Patch(6e-3 * std::exp(0.8 * u(rng)), 6e-3 * std::exp(0.8 * u(rng)), 70e3, 0.3);
    in.creep_x = 2e-3 * u(rng);
    in.creep_y = 2e-3 * u(rng);
    in.spin_per_m = 0.5 * u(rng);
    const FastsimTotals base = fastsim.CalcTotals(Corrected(in));
    FastsimInput mirrored = in;  // y -> -y
    mirrored.creep_y = -in.creep_y;
    mirrored.spin_per_m = -in.spin_per_m;
    const FastsimTotals m = fastsim.CalcTotals(Corrected(mirrored));
    FastsimInput reversed = in;
    reversed.creep_x = -in.creep_x;
    reversed.creep_y = -in.creep_y;
    reversed.spin_per_m = -in.spin_per_m;
    const FastsimTotals r = fastsim.CalcTotals(Corrected(reversed));
    const double tol = 1e-9 * MuN(in);
    EXPECT_NEAR(m.fx_n, base.fx_n, tol) << k;
    EXPECT_NEAR(m.fy_n, -base.fy_n, tol) << k;
    EXPECT_NEAR(m.mz_n_m, -base.mz_n_m, tol * in.a_m) << k;
    EXPECT_NEAR(r.fx_n, -base.fx_n, tol) << k;
    EXPECT_NEAR(r.fy_n, -base.fy_n, tol) << k;
    EXPECT_NEAR(r.mz_n_m, -base.mz_n_m, tol * in.a_m) << k;
  }
}

// The correction leaves the linear theory alone: at 0.1 % of saturation the corrected forces
// are Kalker's linear theory, Fx = -G c^2 C11 xi, Fy = -G c^2 (C22 eta + c C23 phi), within
// 0.5 % (kalker.h), the correction being of second order in the creepage. And the local work
// with K-hat adds up to the corrected global work at every level.
TEST(ExactCorrection, LeavesTheLinearTheoryAndKeepsTheLocalWorkConsistent) {
  const Fastsim fastsim(20, 20);
  FastsimField field(20, 20);
  FastsimInput in = Patch(7e-3, 4e-3, 80e3, 0.3);
  const KalkerCoefficients k = CalcKalkerCoefficients(in.a_m / in.b_m, in.poisson_ratio);
  const double c = std::sqrt(in.a_m * in.b_m), g = in.shear_modulus_pa;
  const double saturating_eta = 3 * MuN(in) / (g * c * c * k.c22);
  for (double level : {0.001, 0.3, 1.0, 3.0}) {
    in.creep_x = 0.4 * level * saturating_eta;
    in.creep_y = level * saturating_eta;
    in.spin_per_m = -0.5 * level * saturating_eta / c;
    fastsim.CalcField(Corrected(in), &field);
    if (level == 0.001) {
      const double fx = -g * c * c * k.c11 * in.creep_x;
      const double fy = -g * c * c * (k.c22 * in.creep_y + c * k.c23 * in.spin_per_m);
      EXPECT_NEAR(field.totals.fx_n, fx, 5e-3 * std::abs(fx));
      EXPECT_NEAR(field.totals.fy_n, fy, 5e-3 * std::abs(fy));
    }
    double local = 0;
    for (double w : field.work_n) local += w;
    EXPECT_NEAR(local * field.k_hat, field.totals.work_global_n,
                1e-9 * std::abs(field.totals.work_global_n))
        << level;
    EXPECT_GT(field.totals.work_global_n, 0) << level;
  }
}

}  // namespace
}  // namespace wheelwear::contact
