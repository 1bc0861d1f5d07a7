#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "sim/contact/fastsim.h"
#include "tests/unit/exact_rolling_table.h"

namespace wheelwear::contact {
namespace {

constexpr double kG = 82e9;
constexpr double kN = 80e3;
constexpr double kMu = 0.3;

FastsimInput Case(double a, double b, double xi, double eta, double phi) {
  FastsimInput in = RollingCase(a, b, kN, kMu, kG, 0.28);
  in.creep_x = xi;
  in.creep_y = eta;
  in.spin_per_m = phi;
  return in;
}

class FastsimLinearTheory : public ::testing::TestWithParam<double> {};

// At vanishing creepage FASTSIM with the flexibilities (2.32)-(2.34) reproduces Kalker's linear
// theory (docs/references.md section 1): Fx = -G c^2 C11 xi, Fy = -G c^2 C22 eta - G c^3 C23 phi.
// Within 2% on a fine grid (the tolerance); the remaining error is the strip quadrature.
TEST_P(FastsimLinearTheory, ForcesMatchKalkersCoefficients) {
  const double a_over_b = GetParam();
  const double b = 6e-3, a = a_over_b * b, c = std::sqrt(a * b);
  const KalkerCoefficients k = CalcKalkerCoefficients(a_over_b, 0.28);
  const Fastsim fastsim(100, 100);
  const double xi = 1e-6, eta = 1e-6, phi = 1e-4;

  FastsimTotals t = fastsim.CalcTotals(Case(a, b, xi, 0, 0));
  EXPECT_NEAR(t.fx_n / (-kG * c * c * k.c11 * xi), 1.0, 0.02);
  EXPECT_NEAR(t.fy_n, 0.0, 1e-9 * std::abs(t.fx_n));

  t = fastsim.CalcTotals(Case(a, b, 0, eta, 0));
  EXPECT_NEAR(t.fy_n / (-kG * c * c * k.c22 * eta), 1.0, 0.02);

  t = fastsim.CalcTotals(Case(a, b, 0, 0, phi));
  EXPECT_NEAR(t.fy_n / (-kG * c * c * c * k.c23 * phi), 1.0, 0.02);
  EXPECT_NEAR(t.fx_n, 0.0, 1e-9 * std::abs(t.fy_n));

  // The lateral/spin pair superposes.
  t = fastsim.CalcTotals(Case(a, b, 0, eta, phi));
  EXPECT_NEAR(t.fy_n / (-kG * c * c * k.c22 * eta - kG * c * c * c * k.c23 * phi), 1.0, 0.02);
  // The spin moment has the sign of Kalker's -G c^4 C33 phi.
  EXPECT_LT(fastsim.CalcTotals(Case(a, b, 0, 0, phi)).mz_n_m, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Shapes, FastsimLinearTheory, ::testing::Values(0.2, 0.5, 1.0, 2.0, 5.0));

// Full slip: the force is mu N (Coulomb) whatever the direction of the creepage. With the
// parabolic bound the midpoint quadrature of the pressure is exact to 1/(2 n^2) per strip.
TEST(Fastsim, SaturatesAtMuN) {
  const Fastsim fastsim(40, 40);
  for (TractionBound bound : {TractionBound::kParabolic, TractionBound::kElliptic}) {
    for (double angle : {0.0, 0.7, 1.6, 3.0}) {
      FastsimInput in = Case(8e-3, 4e-3, std::cos(angle), std::sin(angle), 0);
      in.bound = bound;
      const FastsimTotals t = fastsim.CalcTotals(in);
      EXPECT_NEAR(std::hypot(t.fx_n, t.fy_n) / (kMu * kN), 1.0, 5e-3) << angle;
      // The force opposes the creepage.
      // (A thin adhesion zone at the leading edge remains at creepage 1: hence 1e-4 rad.)
      EXPECT_NEAR(std::atan2(-t.fy_n, -t.fx_n), std::atan2(std::sin(angle), std::cos(angle)), 1e-4);
    }
  }
}

// The force-creepage curve rises monotonically from the linear slope to mu N (flat once the whole
// patch slips).
TEST(Fastsim, ForceGrowsMonotonicallyToSaturation) {
  const Fastsim fastsim(30, 30);
  double prev = 0;
  for (double xi = 1e-5; xi < 0.1; xi *= 1.5) {
    const double f = -fastsim.CalcTotals(Case(6e-3, 5e-3, xi, 0, 0)).fx_n;
    EXPECT_GE(f, prev * (1 - 1e-12));
    EXPECT_LE(f, kMu * kN * 1.005);
    prev = f;
  }
  EXPECT_GT(prev, 0.99 * kMu * kN);
}

// Reversing every creepage reverses every force and the moment, exactly.
TEST(Fastsim, OddInCreepage) {
  const Fastsim fastsim(20, 20);
  const FastsimTotals p = fastsim.CalcTotals(Case(6e-3, 4e-3, 4e-4, -3e-4, 0.2));
  const FastsimTotals m = fastsim.CalcTotals(Case(6e-3, 4e-3, -4e-4, 3e-4, -0.2));
  EXPECT_DOUBLE_EQ(p.fx_n, -m.fx_n);
  EXPECT_DOUBLE_EQ(p.fy_n, -m.fy_n);
  EXPECT_DOUBLE_EQ(p.mz_n_m, -m.mz_n_m);
  EXPECT_DOUBLE_EQ(p.work_global_n, m.work_global_n);
}

// No creepage, no force and no work.
TEST(Fastsim, NoCreepageNoForceNoWork) {
  const Fastsim fastsim(20, 20);
  FastsimField field(20, 20);
  fastsim.CalcField(Case(6e-3, 4e-3, 0, 0, 0), &field);
  EXPECT_EQ(field.totals.fx_n, 0.0);
  EXPECT_EQ(field.totals.fy_n, 0.0);
  EXPECT_EQ(field.totals.mz_n_m, 0.0);
  EXPECT_EQ(field.work_local_n, 0.0);
  EXPECT_EQ(field.slip_area_fraction, 0.0);
}

// Pure spin: the slip region is symmetric about the x-axis (thesis Fig. 16), Fx vanishes, and at
// small spin the slip sits at the edges of the patch.
TEST(Fastsim, PureSpinGivesTheSymmetricPatternOfFigure16) {
  const int n = 24;
  const Fastsim fastsim(n, n);
  FastsimField field(n, n);
  fastsim.CalcField(Case(8e-3, 4e-3, 0, 0, 0.6), &field);
  ASSERT_GT(field.slip_area_fraction, 0.0);
  ASSERT_LT(field.slip_area_fraction, 1.0);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      EXPECT_EQ(field.slipping[static_cast<size_t>(j * n + i)],
                field.slipping[static_cast<size_t>((n - 1 - j) * n + i)])
          << "strip " << j << " cell " << i;
    }
  }
  EXPECT_NEAR(field.totals.fx_n, 0.0, 1e-9 * kMu * kN);
  EXPECT_NE(field.totals.fy_n, 0.0);
  // The outermost strips slip more than the central ones.
  auto slipping_in_strip = [&](int j) {
    int count = 0;
    for (int i = 0; i < n; ++i) count += field.slipping[static_cast<size_t>(j * n + i)];
    return count;
  };
  EXPECT_GE(slipping_in_strip(0), slipping_in_strip(n / 2));
}

// Work is dissipated only where the patch slips, and never negative. The last cell of each strip
// also carries the elastic energy released at the trailing edge, where the bound falls to zero.
TEST(Fastsim, WorkIsDoneOnlyInTheSlipRegion) {
  const int n = 30;
  const Fastsim fastsim(n, n);
  FastsimField field(n, n);
  fastsim.CalcField(Case(6e-3, 4e-3, 1e-3, 5e-4, 0.3), &field);
  ASSERT_GT(field.slip_area_fraction, 0.05);
  ASSERT_LT(field.slip_area_fraction, 0.95);
  for (size_t k = 0; k < field.work_n.size(); ++k) {
    EXPECT_GE(field.work_n[k], 0.0);
    const bool trailing = k % n == n - 1;
    if (!field.slipping[k]) {
      EXPECT_EQ(field.slip_x[k], 0.0);
      EXPECT_EQ(field.slip_y[k], 0.0);
      if (!trailing) {
        EXPECT_EQ(field.work_n[k], 0.0);
      }
    }
  }
  double strips = 0;
  for (double w : field.strip_work_n) strips += w;
  EXPECT_NEAR(strips, field.work_local_n, 1e-12 * field.work_local_n);
}

// Without spin, global (4.7) and local (4.10) work agree up to the discretisation error, which
// shrinks at second order as the grid is refined (4.11), so K-hat (4.12) tends to 1.
TEST(Fastsim, GlobalAndLocalWorkConvergeWithTheGrid) {
  for (double scale : {0.3, 1.0, 10.0}) {  // partial slip to full slip
    const FastsimInput in = Case(6e-3, 4e-3, 8e-4 * scale, 6e-4 * scale, 0);
    double prev_error = std::numeric_limits<double>::infinity();
    for (int n : {10, 20, 40, 80}) {
      FastsimField field(n, n);
      Fastsim(n, n).CalcField(in, &field);
      const double error = std::abs(field.k_hat - 1.0);
      EXPECT_LT(error, prev_error) << "scale " << scale << " n " << n;
      prev_error = error;
    }
    EXPECT_LT(prev_error, 0.005) << "scale " << scale;
  }
}

// With spin, the thesis' spin flexibility L3 (2.34), calibrated apart from L1 and L2, makes the
// local slip differ from the kinematic one, so K-hat settles at a value of its own; the thesis
// scales the local distribution by it (4.12, 4.18). That value must not depend on the grid.
TEST(Fastsim, KHatWithSpinIsGridIndependent) {
  const FastsimInput in = Case(6e-3, 4e-3, 8e-4, 6e-4, 0.5);
  FastsimField coarse(80, 80);
  FastsimField fine(160, 160);
  Fastsim(80, 80).CalcField(in, &coarse);
  Fastsim(160, 160).CalcField(in, &fine);
  EXPECT_NEAR(coarse.k_hat, fine.k_hat, 0.005);
  EXPECT_GT(fine.k_hat, 0.8);
  EXPECT_LT(fine.k_hat, 1.2);
}

// The forces converge as the grid is refined, towards the value of a much finer grid.
TEST(Fastsim, ForcesConvergeWithTheGrid) {
  const FastsimInput in = Case(6e-3, 4e-3, 6e-4, 4e-4, 0.3);
  const FastsimTotals reference = Fastsim(400, 400).CalcTotals(in);
  double prev_error = std::numeric_limits<double>::infinity();
  for (int n : {5, 10, 20, 40, 80}) {
    const FastsimTotals t = Fastsim(n, n).CalcTotals(in);
    const double error = std::hypot(t.fx_n - reference.fx_n, t.fy_n - reference.fy_n);
    EXPECT_LT(error, prev_error) << n;
    prev_error = error;
  }
  EXPECT_LT(prev_error, 2e-3 * std::hypot(reference.fx_n, reference.fy_n));
}

// The totals-only variant is the same computation.
// Coulomb's law in every slipping cell (docs/model.md, "FASTSIM", departure 1): the traction is on
// the bound, mu times Kalker's parabolic pressure 2N/(pi a b)(1 - x^2/a^2 - y^2/b^2), and opposes
// the slip it leaves. An elongated patch (L1 != L2) with spin, on an odd number of strips (the
// kernel walks strips in pairs, the last alone).
TEST(Fastsim, EverySlippingCellIsOnTheBoundAndOpposesItsSlip) {
  const double a = 9e-3, b = 4e-3;
  const Fastsim fastsim(24, 17);
  FastsimField field(24, 17);
  fastsim.CalcField(Case(a, b, 1.2e-3, -8e-4, 0.6), &field);
  const double g_max = kMu * 2.0 * kN / (std::numbers::pi * a * b);
  int slipping = 0;
  for (size_t k = 0; k < field.x_m.size(); ++k) {
    if (!field.slipping[k]) continue;
    ++slipping;
    const double x = field.x_m[k], y = field.y_m[k];
    const double bound = g_max * (1.0 - x * x / (a * a) - y * y / (b * b));
    const double p = std::hypot(field.px_pa[k], field.py_pa[k]);
    EXPECT_NEAR(p / bound, 1.0, 1e-11) << k;
    const double s = std::hypot(field.slip_x[k], field.slip_y[k]);
    const double cross = field.px_pa[k] * field.slip_y[k] - field.py_pa[k] * field.slip_x[k];
    const double dot = field.px_pa[k] * field.slip_x[k] + field.py_pa[k] * field.slip_y[k];
    EXPECT_LT(std::abs(cross) / (p * s), 1e-9) << k;
    EXPECT_LT(dot, 0.0) << k;
  }
  EXPECT_GT(slipping, 40);
  EXPECT_LT(slipping, 24 * 17);
}

TEST(Fastsim, TotalsVariantAgreesWithTheFieldVariant) {
  const Fastsim fastsim(20, 15);
  FastsimField field(20, 15);
  const FastsimInput in = Case(5e-3, 7e-3, 3e-4, -2e-4, 0.4);
  fastsim.CalcField(in, &field);
  const FastsimTotals t = fastsim.CalcTotals(in);
  EXPECT_EQ(t.fx_n, field.totals.fx_n);
  EXPECT_EQ(t.fy_n, field.totals.fy_n);
  EXPECT_EQ(t.mz_n_m, field.totals.mz_n_m);
}

// The kernel that takes four strips at a time (AVX2) gives the scalar kernel's results to the
// bit: every local output and every total, on both bounds and on a patch given strip by strip,
// at strip counts that do and do not divide by four, in adhesion, partial and full slip, with
// spin. 600 random cases of each kind (a fixed seed).
TEST(Fastsim, TheVectorKernelGivesTheScalarResultsToTheBit) {
  if (!Fastsim::Avx2Available()) GTEST_SKIP() << "this CPU has no AVX2";
  std::mt19937_64 rng(20261221);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto expect_same = [](const FastsimField& a, const FastsimField& b) {
    EXPECT_EQ(a.px_pa, b.px_pa);
    EXPECT_EQ(a.py_pa, b.py_pa);
    EXPECT_EQ(a.slip_x, b.slip_x);
    EXPECT_EQ(a.slip_y, b.slip_y);
    EXPECT_EQ(a.slipping, b.slipping);
    EXPECT_EQ(a.work_n, b.work_n);
    EXPECT_EQ(a.x_m, b.x_m);
    EXPECT_EQ(a.y_m, b.y_m);
    EXPECT_EQ(a.area_m2, b.area_m2);
    EXPECT_EQ(a.strip_y_m, b.strip_y_m);
    EXPECT_EQ(a.strip_work_n, b.strip_work_n);
    EXPECT_EQ(a.totals.fx_n, b.totals.fx_n);
    EXPECT_EQ(a.totals.fy_n, b.totals.fy_n);
    EXPECT_EQ(a.totals.mz_n_m, b.totals.mz_n_m);
    EXPECT_EQ(a.work_local_n, b.work_local_n);
    EXPECT_EQ(a.slip_area_fraction, b.slip_area_fraction);
  };
  int slipping_cells = 0, cells = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const int nx = 3 + static_cast<int>(unit(rng) * 30);
    const int ny = 1 + static_cast<int>(unit(rng) * 30);
    const double b = 2e-3 + 8e-3 * unit(rng);
    const double a = b * (0.3 + 3.0 * unit(rng));
    // Creepages from adhesion to full slip (|xi| up to 1 %), spin up to 3 1/m.
    const double scale = std::pow(10.0, -5.0 + 3.0 * unit(rng));
    FastsimInput in = Case(a, b, scale * (2 * unit(rng) - 1), scale * (2 * unit(rng) - 1),
                           3.0 * (2 * unit(rng) - 1) * (unit(rng) < 0.7 ? 1 : 0));
    in.bound = trial % 2 == 0 ? TractionBound::kParabolic : TractionBound::kElliptic;
    const Fastsim scalar(nx, ny, FastsimKernel::kScalar), vector(nx, ny);
    ASSERT_FALSE(scalar.vectorized());
    ASSERT_TRUE(vector.vectorized());
    FastsimField fs(nx, ny), fv(nx, ny);
    scalar.CalcField(in, &fs);
    vector.CalcField(in, &fv);
    expect_same(fs, fv);
    const FastsimTotals ts = scalar.CalcTotals(in), tv = vector.CalcTotals(in);
    EXPECT_EQ(ts.fx_n, tv.fx_n);
    EXPECT_EQ(ts.fy_n, tv.fy_n);
    EXPECT_EQ(ts.mz_n_m, tv.mz_n_m);
    EXPECT_EQ(ts.work_global_n, tv.work_global_n);
    for (const std::uint8_t c : fs.slipping) slipping_cells += c;
    cells += nx * ny;

    // A patch given strip by strip: strips of random lengths and peaks, and on every other
    // trial their own rolling radii (up to 0.1 mm off the tangent).
    StripPatch patch;
    patch.strip_width_m = 2 * b / ny;
    for (int j = 0; j < ny; ++j) {
      patch.y_m.push_back(-b + (j + 0.5) * patch.strip_width_m);
      patch.half_length_m.push_back(a * (0.2 + 0.8 * unit(rng)));
      patch.peak_pressure_pa.push_back(1e9 * unit(rng));
      patch.rolling_radius_offset_m.push_back(1e-4 * (2 * unit(rng) - 1));
    }
    patch.equivalent_a_m = a;
    patch.equivalent_b_m = b;
    StripPatchInput on = OnPatch(in, patch);
    if (trial % 4 < 2) on.rolling_rate_per_m = 1.0 / 0.46;
    scalar.CalcField(on, &fs);
    vector.CalcField(on, &fv);
    expect_same(fs, fv);
    EXPECT_EQ(scalar.CalcTotals(on).fy_n, vector.CalcTotals(on).fy_n);
    if (::testing::Test::HasFailure()) {
      ADD_FAILURE() << "trial " << trial << ": nx " << nx << " ny " << ny;
      break;
    }
  }
  // The cases span adhesion and slip.
  EXPECT_GT(slipping_cells, cells / 5);
  EXPECT_LT(slipping_cells, cells * 4 / 5);
}

}  // namespace
}  // namespace wheelwear::contact
