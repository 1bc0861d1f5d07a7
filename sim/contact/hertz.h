// Hertz's solution for two elastic bodies touching at a point (Johnson, Contact Mechanics, 1985,
// section 4.2; formulas as collected in docs/references.md section 2).
//
// The gap between the undeformed surfaces near the contact is h = A x^2 + B y^2, with x the
// rolling direction and y lateral; for a wheel on a straight rail
//   A = 1 / (2 R_rolling),   B = (1 / R_wheel_transverse + 1 / R_rail_transverse) / 2,
// a concave (hollow) wheel profile having a negative transverse radius. With g = minor/major
// semi-axis and e^2 = 1 - g^2, the shape follows from
//   B_major / A_major ... = [E(e)/g^2 - K(e)] / [K(e) - E(e)]   (larger over smaller curvature),
// the size from  major = [2 E(e)/(pi g^2)]^(1/3) [3 N / (4 E* (A + B))]^(1/3),  minor = g major,
// the peak pressure p0 = 3 N / (2 pi a b) and the approach delta = minor^2 (A + B) K(e)/E(e),
// K, E being the complete elliptic integrals of modulus e. Exact, no curve fits.
#pragma once

namespace wheelwear::contact {

// Why a Hertz solution does not exist. Hertz needs a convex gap: both relative curvatures
// positive. A conformal or concave contact (the flange root of a worn wheel on the gauge corner)
// makes one of them zero or negative: the case that stopped the thesis' program.
enum class HertzCondition {
  kOk,
  kNonPositiveCurvature,  // A <= 0 or B <= 0: conformal or concave contact
  kInvalidInput,          // a non-finite or non-positive force, modulus, or radius
};

const char* Describe(HertzCondition condition);

struct HertzPatch {
  double a_m = 0;         // semi-axis in the rolling direction
  double b_m = 0;         // lateral semi-axis
  double p0_pa = 0;       // peak pressure
  double approach_m = 0;  // mutual approach of distant points
};

struct HertzResult {
  HertzCondition condition = HertzCondition::kInvalidInput;
  HertzPatch patch;
  bool ok() const { return condition == HertzCondition::kOk; }
};

// The effective modulus E* of two bodies, 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2.
double EffectiveModulus(double youngs_1_pa, double poisson_1, double youngs_2_pa, double poisson_2);

// From the relative curvatures A (x, rolling) and B (y, lateral), in 1/m.
HertzResult CalcHertzFromCurvatures(double curvature_a_per_m, double curvature_b_per_m,
                                    double normal_force_n, double effective_modulus_pa);

// For a wheel on a straight rail of the same material, touching at contact angle delta (between
// the contact normal and the wheel's radial plane through the point). A wheel profile concave at
// the contact has a negative transverse radius; an infinite radius (a flat, a cone) is given as
// +/-inf. The wheel's curvature along the rolling direction is cos(delta) / r (Meusnier's theorem
// on its surface of revolution): on a 70 deg flank a third of 1 / r.
HertzResult CalcWheelRailHertz(double rolling_radius_m, double contact_angle_rad,
                               double wheel_transverse_radius_m, double rail_transverse_radius_m,
                               double normal_force_n, double youngs_modulus_pa,
                               double poisson_ratio);

// The shape alone: the ratio g = minor/major semi-axis for curvatures of ratio
// larger/smaller >= 1 (1 for a circle), and the coefficients m, n of the semi-axes
// (docs/references.md, table of m and n).
struct HertzShape {
  double g = 1;
  double m = 1;
  double n = 1;
  double k_over_e = 1;  // K(e)/E(e)
};
// Interpolated (cubic, in ln ratio) from a table of SolveHertzShape built once per process, to
// about 1e-12 relative, up to a ratio of e^12; solved beyond.
HertzShape CalcHertzShape(double curvature_ratio);
// Solved from Hertz's relation between the ratio and the elliptic integrals, to rounding.
HertzShape SolveHertzShape(double curvature_ratio);

// The complete elliptic integrals K(k) and E(k) of the first and second kinds, from the
// complementary modulus k' = sqrt(1 - k^2) in (0, 1] (the arithmetic-geometric mean, Abramowitz
// and Stegun 17.6; exact to rounding, and without cancellation as k' -> 0, where K grows as
// ln(4/k')).
struct CompleteEllipticIntegrals {
  double k;
  double e;
};
CompleteEllipticIntegrals CalcCompleteEllipticIntegrals(double complementary_modulus);

}  // namespace wheelwear::contact
