// The exact theory of steady rolling (sim/contact/exact_rolling.h) against independent references:
// CONTACT's published solutions on the same grid, Kalker's linear theory, full slip, symmetry.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/contact/exact_rolling.h"
#include "sim/contact/kalker.h"
#include "tests/support/test_data.h"
#include "tests/unit/exact_rolling_table.h"

namespace wheelwear::contact {
namespace {

FastsimInput Case(double a_m, double b_m, double normal_force_n, double mu, double poisson) {
  return RollingCase(a_m, b_m, normal_force_n, mu, 82e9, poisson);
}

// CONTACT's traction curve example (github.com/eve70a/CONTACT, examples/tractcurv.inp and its
// reference output tractcurv.ref_out, Apache 2.0; the Eurosprinter case of Polach 2005): a Hertz
// patch of a = 6.304 mm, b = 12.61 mm, N = 106.7 kN, mu = 0.33, G = 82 GPa, nu = 0.28, on CONTACT's
// grid of 48 x 44 elements over 1.1 times the ellipse's box, pure longitudinal creepage. CONTACT
// solves the discrete normal problem too (1384 elements in contact against our 1376); the
// tangential problem is the same discretisation.
TEST(ExactRolling, ReproducesContactsTractionCurveOnItsGrid) {
  struct Point {
    double creep_x, fx_over_mu_n;
    int slipping;  // CONTACT's count of slipping elements
  };
  const Point points[] = {{1e-5, -7.015e-3, 2}, {4e-4, -0.2588, 202}, {8e-4, -0.4742, 408}};
  ExactRollingGrid grid;
  grid.nx = 48;
  grid.ny = 44;
  grid.scale = 1.1;
  for (const Point& p : points) {
    FastsimInput in = Case(6.304e-3, 12.61e-3, 106.7e3, 0.33, 0.28);
    in.creep_x = p.creep_x;
    const ExactRollingResult r = SolveExactRolling(in, grid);
    ASSERT_TRUE(r.converged) << p.creep_x;
    EXPECT_NEAR(r.totals.fx_n / (0.33 * 106.7e3), p.fx_over_mu_n, 0.005 * std::abs(p.fx_over_mu_n))
        << p.creep_x;
    EXPECT_NEAR(r.totals.fy_n, 0.0, 1e-9 * 106.7e3);
    EXPECT_NEAR(r.elements_slipping, p.slipping, 0.03 * p.slipping + 2) << p.creep_x;
  }
}

// CONTACT's FASTSIM example, its first case, the half-space solution (examples/fastsim.inp and
// fastsim.ref_out): a = 8 mm, b = 4 mm, N = 82 kN, mu = 0.3, eta = -6.25e-4, phi = 0.625 1/m,
// 44 x 44 elements over 1.1 times the box: Fy = -0.6074 mu N, Mz = -48.21 N m, 920 of 1276
// elements slipping. With spin the forces depend more on the edge elements' pressures, where
// CONTACT's discrete normal solution (12 elements more in contact) and our sampled Hertz
// pressure differ: they agree within 2 %.
TEST(ExactRolling, AgreesWithContactsSpinCaseWithinTheNormalDiscretisation) {
  FastsimInput in = Case(8e-3, 4e-3, 82e3, 0.3, 0.28);
  in.creep_y = -6.25e-4;
  in.spin_per_m = 0.625;
  ExactRollingGrid grid;
  grid.nx = 44;
  grid.ny = 44;
  grid.scale = 1.1;
  const ExactRollingResult r = SolveExactRolling(in, grid);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.totals.fy_n / (0.3 * 82e3), -0.6074, 0.02 * 0.6074);
  EXPECT_NEAR(r.totals.mz_n_m, -48.21, 0.02 * 48.21);
  EXPECT_NEAR(r.totals.fx_n, 0.0, 1e-6 * 82e3);
  EXPECT_NEAR(static_cast<double>(r.elements_slipping) / r.elements_in_contact, 920.0 / 1276, 0.05);
}

// At vanishing creepage the exact theory is Kalker's linear theory (Kalker 1990, Table E.3, as
// kalker.h carries it): Fx = -G c^2 C11 xi, Fy = -G c^2 (C22 eta + c C23 phi),
// Mz = -G c^4 C33 phi under pure spin. The discretisation converges to first order in the
// element size, so the reference is extrapolated from n and 2n elements across the shorter
// axis (square elements): 2 F(2n) - F(n).
struct LinearCase {
  double a_over_b;
  int n;
};

class ExactRollingLinearTheory : public ::testing::TestWithParam<LinearCase> {};

TEST_P(ExactRollingLinearTheory, ApproachesKalkersCoefficients) {
  const auto [a_over_b, n] = GetParam();
  const double c = 6e-3;
  const double a = c * std::sqrt(a_over_b), b = c / std::sqrt(a_over_b);
  const double g_mod = 82e9;
  // C11, C22, C23 at nu = 0.25, a column of Kalker's table; C33 at nu = 0.3, the one tabulated.
  double c11[2], c22[2], c23[2], c33[2];
  for (int level = 0; level < 2; ++level) {
    const int across = n << level;
    const ExactRollingGrid grid = SquareGrid(a, b, across);
    FastsimInput in = Case(a, b, 80e3, 0.3, 0.25);
    in.creep_x = 1e-7;
    const ExactRollingResult x = SolveExactRolling(in, grid);
    in.creep_x = 0;
    in.creep_y = 1e-7;
    const ExactRollingResult y = SolveExactRolling(in, grid);
    in.creep_y = 0;
    in.spin_per_m = 1e-5;
    const ExactRollingResult spin = SolveExactRolling(in, grid);
    in.poisson_ratio = 0.3;
    const ExactRollingResult spin_03 = SolveExactRolling(in, grid);
    for (const ExactRollingResult* r : {&x, &y, &spin, &spin_03}) {
      ASSERT_TRUE(r->converged);
      EXPECT_EQ(r->elements_slipping, 0);
    }
    c11[level] = -x.totals.fx_n / (g_mod * c * c * 1e-7);
    c22[level] = -y.totals.fy_n / (g_mod * c * c * 1e-7);
    c23[level] = -spin.totals.fy_n / (g_mod * c * c * c * 1e-5);
    c33[level] = -spin_03.totals.mz_n_m / (g_mod * c * c * c * c * 1e-5);
  }
  const KalkerCoefficients k25 = CalcKalkerCoefficients(a_over_b, 0.25);
  const KalkerCoefficients k30 = CalcKalkerCoefficients(a_over_b, 0.3);
  auto extrapolated = [](const double* v) { return 2 * v[1] - v[0]; };
  EXPECT_NEAR(extrapolated(c11), k25.c11, 0.01 * k25.c11);
  EXPECT_NEAR(extrapolated(c22), k25.c22, 0.01 * k25.c22);
  EXPECT_NEAR(extrapolated(c23), k25.c23, 0.015 * k25.c23);
  EXPECT_NEAR(extrapolated(c33), k30.c33, 0.02 * k30.c33);
}

INSTANTIATE_TEST_SUITE_P(Shapes, ExactRollingLinearTheory,
                         ::testing::Values(LinearCase{0.5, 16}, LinearCase{1.0, 24},
                                           LinearCase{2.0, 16}));

// Full slip: every element slips against the rigid slip, and the force is mu N (the pressure
// carries N exactly), whatever the grid.
TEST(ExactRolling, FullSlipGivesMuN) {
  FastsimInput in = Case(6e-3, 4e-3, 80e3, 0.3, 0.28);
  in.creep_x = 0.03;
  in.creep_y = -0.04;
  ExactRollingGrid grid;
  grid.nx = 20;
  grid.ny = 16;
  const ExactRollingResult r = SolveExactRolling(in, grid);
  ASSERT_TRUE(r.converged);
  EXPECT_EQ(r.elements_slipping, r.elements_in_contact);
  EXPECT_NEAR(std::hypot(r.totals.fx_n, r.totals.fy_n), 0.3 * 80e3, 1e-3 * 0.3 * 80e3);
  // Opposing the rigid slip (0.6, -0.8) up to the elastic part of the slip.
  EXPECT_NEAR(r.totals.fx_n / (0.3 * 80e3), -0.6, 2e-3);
  EXPECT_NEAR(r.totals.fy_n / (0.3 * 80e3), 0.8, 2e-3);
}

// Mirror symmetry in y: (xi, eta, phi) -> (xi, -eta, -phi) gives (Fx, -Fy, -Mz); and reversing
// every creepage reverses every force.
TEST(ExactRolling, IsSymmetricUnderMirrorAndReversal) {
  FastsimInput in = Case(5e-3, 7e-3, 80e3, 0.3, 0.28);
  in.creep_x = 4e-4;
  in.creep_y = 5e-4;
  in.spin_per_m = 0.4;
  ExactRollingGrid grid;
  grid.nx = 20;
  grid.ny = 24;
  const FastsimTotals base = SolveExactRolling(in, grid).totals;
  FastsimInput mirror = in;
  mirror.creep_y = -in.creep_y;
  mirror.spin_per_m = -in.spin_per_m;
  const FastsimTotals m = SolveExactRolling(mirror, grid).totals;
  const double tol = 1e-7 * 0.3 * 80e3;
  EXPECT_NEAR(m.fx_n, base.fx_n, tol);
  EXPECT_NEAR(m.fy_n, -base.fy_n, tol);
  EXPECT_NEAR(m.mz_n_m, -base.mz_n_m, tol * in.b_m);
  FastsimInput reversed = in;
  reversed.creep_x = -in.creep_x;
  reversed.creep_y = -in.creep_y;
  reversed.spin_per_m = -in.spin_per_m;
  const FastsimTotals r = SolveExactRolling(reversed, grid).totals;
  EXPECT_NEAR(r.fx_n, -base.fx_n, tol);
  EXPECT_NEAR(r.fy_n, -base.fy_n, tol);
  EXPECT_NEAR(r.mz_n_m, -base.mz_n_m, tol * in.b_m);
}

// The reference table FASTSIM is measured against (tests/data/exact_rolling/hertz_104.csv,
// written by bench/contact_accuracy): some of its rows, solved again, give the same forces.
std::vector<ExactRollingRow> Table() {
  return ReadExactRollingTable(testing::DataFile("exact_rolling/hertz_104.csv"));
}

TEST(ExactRollingTable, HoldsTheSolversExtrapolatedForces) {
  const std::vector<ExactRollingRow> rows = Table();
  ASSERT_EQ(rows.size(), 104u);
  // The cheaper shapes (a/b 0.5 and 1): saturated, spin with lateral creepage, combined.
  for (size_t i : {3u, 19u, 41u, 50u}) {
    ExactRollingRow again = rows[i];
    ASSERT_TRUE(SolveRow(&again)) << i;
    const ExactRollingRow& row = rows[i];
    const double mu_n = row.in.friction_coefficient * row.in.normal_force_n;
    EXPECT_NEAR(again.fx_n, row.fx_n, 1e-6 * mu_n) << i;
    EXPECT_NEAR(again.fy_n, row.fy_n, 1e-6 * mu_n) << i;
    EXPECT_NEAR(again.mz_n_m, row.mz_n_m, 1e-6 * mu_n * row.in.a_m) << i;
  }
}

// FASTSIM's force error |F - F_exact| / (mu N) over the 104 cases, with the parabolic bound at
// the dynamics' grid (10 x 10) and the wear's (20 x 20). Measured (docs/model.md, "FASTSIM
// against the exact theory"): worst 0.173 and mean 0.046 at 10 x 10, 0.147 and 0.039 at
// 20 x 20. FASTSIM alone does not meet issue 23's goal (at worst 0.04 and on average 0.01);
// corrected to the exact theory it does (contact_exact_correction_test.cc). These bounds hold
// FASTSIM's own measured accuracy, so that a change that makes it worse fails here.
TEST(ExactRollingTable, BoundsFastsimsErrors) {
  const std::vector<ExactRollingRow> rows = Table();
  ASSERT_EQ(rows.size(), 104u);
  struct Bound {
    int grid;
    double worst, mean;
  };
  for (const Bound& b : {Bound{10, 0.18, 0.05}, Bound{20, 0.155, 0.042}}) {
    const Fastsim fastsim(b.grid, b.grid);
    double worst = 0, sum = 0;
    for (size_t i = 0; i < rows.size(); ++i) {
      const ExactRollingRow& row = rows[i];
      const FastsimTotals t = fastsim.CalcTotals(row.in);
      const double e = std::hypot(t.fx_n - row.fx_n, t.fy_n - row.fy_n) /
                       (row.in.friction_coefficient * row.in.normal_force_n);
      worst = std::max(worst, e);
      sum += e;
      // Where it is good: pure creepage, on every shape and level (measured at most 0.035 at
      // 10 x 10 and 0.040 at 20 x 20).
      if (row.in.spin_per_m == 0 && (row.in.creep_x == 0 || row.in.creep_y == 0)) {
        EXPECT_LE(e, 0.045) << "row " << i << ", " << b.grid << " x " << b.grid;
      }
    }
    RecordProperty("fastsim_" + std::to_string(b.grid) + "_worst", std::to_string(worst));
    RecordProperty("fastsim_" + std::to_string(b.grid) + "_mean", std::to_string(sum / 104));
    EXPECT_LE(worst, b.worst) << b.grid;
    EXPECT_LE(sum / 104, b.mean) << b.grid;
  }
}

}  // namespace
}  // namespace wheelwear::contact
