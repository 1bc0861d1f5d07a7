#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "sim/contact/kalker.h"

namespace wheelwear::contact {
namespace {

constexpr double kPi = std::numbers::pi;

// Rows of Kalker 1990, Table E.3 (docs/references.md section 1 [A]), including the two entries
// printed wrong in public copies: C11(nu 0.5, a/b 2.5) = 6.57 and C23(nu 0.25, a/b 0.8) = 1.25.
TEST(Kalker, ReproducesTheTableAtItsNodes) {
  struct Entry {
    double a_over_b, nu, c11, c22, c23;
  };
  const Entry entries[] = {{0.1, 0.0, 2.51, 2.51, 0.334},  {0.1, 0.5, 4.85, 2.53, 0.731},
                           {0.5, 0.25, 3.62, 3.01, 0.929}, {0.8, 0.25, 3.91, 3.41, 1.25},
                           {1.0, 0.25, 4.12, 3.67, 1.47},  {1.0, 0.5, 5.20, 3.98, 1.63},
                           {2.5, 0.5, 6.57, 6.31, 3.70},   {5.0, 0.25, 7.78, 8.14, 6.63},
                           {10.0, 0.0, 10.7, 10.7, 12.2},  {10.0, 0.5, 12.9, 16.0, 18.0}};
  for (const Entry& e : entries) {
    const KalkerCoefficients c = CalcKalkerCoefficients(e.a_over_b, e.nu);
    EXPECT_NEAR(c.c11, e.c11, 1e-9) << e.a_over_b << " " << e.nu;
    EXPECT_NEAR(c.c22, e.c22, 1e-9) << e.a_over_b << " " << e.nu;
    EXPECT_NEAR(c.c23, e.c23, 1e-9) << e.a_over_b << " " << e.nu;
  }
}

// At nu = 0 the table has C11 = C22 in every row; the interpolation must keep it between rows.
TEST(Kalker, C11EqualsC22AtZeroPoisson) {
  for (double s = std::log(0.1); s <= std::log(10.0); s += 0.05) {
    const KalkerCoefficients c = CalcKalkerCoefficients(std::exp(s), 0.0);
    EXPECT_NEAR(c.c11, c.c22, 1e-12) << std::exp(s);
  }
}

// a << b: C11 -> pi^2/(4 (1 - nu)), C22 -> pi^2/4 (docs/references.md, Kalker's asymptotes).
TEST(Kalker, NarrowPatchLimit) {
  for (double nu : {0.0, 0.25, 0.3}) {
    const KalkerCoefficients c = CalcKalkerCoefficients(1e-4, nu);
    EXPECT_NEAR(c.c11 / (kPi * kPi / (4 * (1 - nu))), 1.0, 0.03) << nu;
    EXPECT_NEAR(c.c22 / (kPi * kPi / 4), 1.0, 0.03) << nu;
  }
}

// Beyond the table the matched asymptotes continue it without a jump, and the coefficients keep
// growing with a/b where the table does (C11 at nu = 0.5 dips from 4.85 to 4.80 between
// a/b = 0.1 and 0.3 in Kalker's own table, so C11 is checked for nu <= 0.28 only).
TEST(Kalker, ContinuousAndMonotoneAcrossTheWholeRange) {
  for (double nu : {0.0, 0.28, 0.5}) {
    KalkerCoefficients prev = CalcKalkerCoefficients(0.01, nu);
    for (double s = std::log(0.01) + 0.01; s <= std::log(100.0); s += 0.01) {
      const KalkerCoefficients c = CalcKalkerCoefficients(std::exp(s), nu);
      if (nu <= 0.28) {
        EXPECT_GT(c.c11, prev.c11 - 1e-12) << std::exp(s);
      }
      EXPECT_GT(c.c22, prev.c22 - 1e-12) << std::exp(s);
      EXPECT_GT(c.c23, prev.c23 - 1e-12) << std::exp(s);
      // Steps of 1% in a/b move no coefficient by more than 3%.
      EXPECT_LT(std::abs(c.c11 / prev.c11 - 1), 0.03) << std::exp(s);
      EXPECT_LT(std::abs(c.c23 / prev.c23 - 1), 0.03) << std::exp(s);
      prev = c;
    }
  }
}

// Between the nu columns: codes interpolating on C, on 1/C or linearly differ by about 0.8% at
// nu = 0.28 (docs/references.md section 1). Ours lies within that spread.
TEST(Kalker, PoissonInterpolationWithinThePublishedSpread) {
  const KalkerCoefficients c = CalcKalkerCoefficients(1.0, 0.28);
  const double linear = 4.12 + (5.20 - 4.12) * 0.03 / 0.25;
  const double inverse = 1.0 / (1 / 4.12 + (1 / 5.20 - 1 / 4.12) * 0.03 / 0.25);
  EXPECT_GT(c.c11, std::min(linear, inverse) * 0.992);
  EXPECT_LT(c.c11, std::max(linear, inverse) * 1.008);
}

// C33 at nu = 0.3 [B] (docs/references.md section 1), at its nodes.
TEST(Kalker, C33AtPoissonPointThree) {
  EXPECT_NEAR(CalcKalkerCoefficients(0.1, 0.3).c33, 8.964, 1e-9);
  EXPECT_NEAR(CalcKalkerCoefficients(1.0, 0.3).c33, 1.184, 1e-9);
  EXPECT_NEAR(CalcKalkerCoefficients(10.0, 0.3).c33, 0.4664, 1e-9);
}

}  // namespace
}  // namespace wheelwear::contact
