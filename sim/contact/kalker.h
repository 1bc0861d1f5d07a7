// Kalker's creepage and spin coefficients of the linear theory (Kalker 1990, "Three-dimensional
// elastic bodies in rolling contact", Table E.3; as collected in docs/references.md
// section 1, with its two known misprints corrected):
//   Fx = -G c^2 C11 xi,  Fy = -G c^2 C22 eta - G c^3 C23 phi,  Mz = G c^3 C23 eta - G c^4 C33 phi,
// c = sqrt(a b), a the semi-axis in the rolling direction.
//
// Interpolation (documented in docs/model.md, "Kalker's coefficients"):
// - in the shape, a monotone piecewise cubic (Fritsch-Carlson) in s = ln(a/b) through the 19
//   rows a/b = 0.1 .. 10;
// - in Poisson's ratio, a quadratic through nu = 0, 0.25, 0.5 in 1/C, which is exact for the
//   1/(1 - nu) law of C11 and C23 in the limit a << b;
// - outside the table (a/b < 0.1 or > 10), Kalker's asymptotic expressions, scaled by a constant
//   so that they meet the table at its end rows.
// C33 is tabulated at nu = 0.3 only in our validated data [B]; it is used for every nu (FASTSIM
// does not use C33: its spin flexibility L3 comes from C23).
#pragma once

namespace wheelwear::contact {

struct KalkerCoefficients {
  double c11 = 0;
  double c22 = 0;
  double c23 = 0;
  double c33 = 0;
};

// `a_over_b` > 0 (a in the rolling direction), 0 <= `poisson_ratio` <= 0.5.
KalkerCoefficients CalcKalkerCoefficients(double a_over_b, double poisson_ratio);

}  // namespace wheelwear::contact
