#include "sim/contact/hertz.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace wheelwear::contact {
namespace {

constexpr double kPi = std::numbers::pi;

// K and E of modulus e = sqrt(1 - g^2) together, by the arithmetic-geometric mean (Abramowitz and
// Stegun 17.6): K = pi / (2 AGM(1, g)), E = K (1 - sum_n 2^(n-1) c_n^2), c_0 = e. The complementary
// modulus is g itself, so nothing is lost to cancellation as g -> 0.
CompleteEllipticIntegrals CalcEllipticKE(double g) {
  double a = 1.0;
  double b = g;
  double c2 = 1.0 - g * g;  // c_0^2
  double sum = 0.5 * c2;    // 2^-1 c_0^2
  double weight = 0.5;
  for (int n = 0; n < 40; ++n) {
    const double a_next = 0.5 * (a + b);
    const double c = 0.5 * (a - b);
    weight *= 2.0;
    sum += weight * c * c;
    b = std::sqrt(a * b);
    a = a_next;
    if (c * c <= 1e-32 * a * a) break;
  }
  const double k = kPi / (2.0 * a);
  return {k, k * (1.0 - sum)};
}

// ln of [E(e)/g^2 - K(e)] / [K(e) - E(e)] at g = exp(s): decreasing from +inf at s -> -inf to 0
// at s = 0, and close to linear in s (slope about -3/2), which suits the secant method.
double LogCurvatureRatioOfShape(double s) {
  const double g = std::exp(s);
  const CompleteEllipticIntegrals ke = CalcEllipticKE(g);
  return std::log((ke.e / (g * g) - ke.k) / (ke.k - ke.e));
}

}  // namespace

CompleteEllipticIntegrals CalcCompleteEllipticIntegrals(double complementary_modulus) {
  return CalcEllipticKE(complementary_modulus);
}

const char* Describe(HertzCondition condition) {
  switch (condition) {
    case HertzCondition::kOk:
      return "ok";
    case HertzCondition::kNonPositiveCurvature:
      return "conformal or concave contact: a relative curvature is not positive, Hertz does not "
             "apply";
    case HertzCondition::kInvalidInput:
      return "invalid input: force, modulus and radii must be finite and positive";
  }
  return "unknown";
}

double EffectiveModulus(double youngs_1_pa, double poisson_1, double youngs_2_pa,
                        double poisson_2) {
  return 1.0 / ((1.0 - poisson_1 * poisson_1) / youngs_1_pa +
                (1.0 - poisson_2 * poisson_2) / youngs_2_pa);
}

HertzShape SolveHertzShape(double curvature_ratio) {
  HertzShape shape;
  // Within 1e-9 of a circle the series of K - E loses its digits; the circle is exact there to
  // far better than any input.
  if (!(curvature_ratio > 1.0 + 1e-9)) return shape;
  // Solve LogCurvatureRatioOfShape(s) = ln(ratio) for s = ln g by the secant method, kept inside a
  // bracket that shrinks at every step (bisection when a secant step leaves it). Hertz's
  // approximation g ~ ratio^(-2/3) starts it within a few percent.
  const double target = std::log(curvature_ratio);
  auto f = [target](double s) { return LogCurvatureRatioOfShape(s) - target; };
  double lo = -60.0;   // f > 0 there (g = 1e-26)
  double hi = -1e-12;  // f < 0 there (ratio 1 + 1e-9 or closer)
  double s0 = std::clamp(-2.0 / 3.0 * target, lo, hi);
  double f0 = f(s0);
  (f0 > 0 ? lo : hi) = s0;
  double s1 = std::clamp(s0 + (f0 > 0 ? 0.01 : -0.01), lo, hi);
  double f1 = f(s1);
  for (int i = 0; i < 100 && f1 != 0.0; ++i) {
    (f1 > 0 ? lo : hi) = s1;
    double next = f1 != f0 ? s1 - f1 * (s1 - s0) / (f1 - f0) : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    s0 = s1;
    f0 = f1;
    s1 = next;
    f1 = f(s1);
    if (std::abs(s1 - s0) <= 1e-14 * (1.0 + std::abs(s1))) break;
  }
  const double g = std::exp(s1);
  const CompleteEllipticIntegrals ke = CalcEllipticKE(g);
  const double k = ke.k;
  const double ee = ke.e;
  shape.g = g;
  shape.m = std::cbrt(2.0 * ee / (kPi * g * g));
  shape.n = std::cbrt(2.0 * ee * g / kPi);
  shape.k_over_e = k / ee;
  return shape;
}

namespace {

// SolveHertzShape at ln ratio = i h, i = 0 .. kShapeNodes. The shape is smooth (analytic) in
// ln ratio, down to the circle at 0, so four-point Lagrange interpolation errs by about
// 3/128 h^4 |f''''|: 1e-13 of g here (g'''' ~ (2/3)^4 g), well under 1e-12 for m, n and K/E.
constexpr int kShapeNodes = 2048;
constexpr double kShapeMaxLog = 12.0;
constexpr double kShapeStep = kShapeMaxLog / kShapeNodes;

struct ShapeTable {
  std::vector<HertzShape> node;
  ShapeTable() : node(kShapeNodes + 1) {
    for (int i = 0; i <= kShapeNodes; ++i) {
      node[static_cast<size_t>(i)] = SolveHertzShape(std::exp(i * kShapeStep));
    }
  }
};

}  // namespace

HertzShape CalcHertzShape(double curvature_ratio) {
  if (!(curvature_ratio > 1.0 + 1e-9)) return {};
  const double t = std::log(curvature_ratio) / kShapeStep;
  if (!(t < kShapeNodes - 1)) return SolveHertzShape(curvature_ratio);
  static const ShapeTable table;
  // Nodes i-1 .. i+2 around t (0 .. 3 in the first interval).
  const int i = std::max(1, static_cast<int>(t));
  const double u = t - i;  // in [-1, 1) at the first node, [0, 1) elsewhere
  const double w[4] = {-u * (u - 1) * (u - 2) / 6, (u + 1) * (u - 1) * (u - 2) / 2,
                       -(u + 1) * u * (u - 2) / 2, (u + 1) * u * (u - 1) / 6};
  const HertzShape* p = &table.node[static_cast<size_t>(i - 1)];
  HertzShape s{0, 0, 0, 0};
  for (int k = 0; k < 4; ++k) {
    s.g += w[k] * p[k].g;
    s.m += w[k] * p[k].m;
    s.n += w[k] * p[k].n;
    s.k_over_e += w[k] * p[k].k_over_e;
  }
  return s;
}

HertzResult CalcHertzFromCurvatures(double curvature_a_per_m, double curvature_b_per_m,
                                    double normal_force_n, double effective_modulus_pa) {
  HertzResult result;
  if (!std::isfinite(curvature_a_per_m) || !std::isfinite(curvature_b_per_m) ||
      !std::isfinite(normal_force_n) || !(normal_force_n > 0) ||
      !std::isfinite(effective_modulus_pa) || !(effective_modulus_pa > 0)) {
    result.condition = HertzCondition::kInvalidInput;
    return result;
  }
  if (!(curvature_a_per_m > 0) || !(curvature_b_per_m > 0)) {
    result.condition = HertzCondition::kNonPositiveCurvature;
    return result;
  }
  const double sum = curvature_a_per_m + curvature_b_per_m;
  const double larger = std::max(curvature_a_per_m, curvature_b_per_m);
  const double smaller = std::min(curvature_a_per_m, curvature_b_per_m);
  const HertzShape shape = CalcHertzShape(larger / smaller);
  const double scale = std::cbrt(3.0 * normal_force_n / (4.0 * effective_modulus_pa * sum));
  const double major = shape.m * scale;
  const double minor = shape.n * scale;
  // The major axis lies along the direction of the smaller curvature.
  const bool major_along_x = curvature_a_per_m <= curvature_b_per_m;
  result.patch.a_m = major_along_x ? major : minor;
  result.patch.b_m = major_along_x ? minor : major;
  result.patch.p0_pa = 3.0 * normal_force_n / (2.0 * kPi * major * minor);
  result.patch.approach_m = minor * minor * sum * shape.k_over_e;
  result.condition = HertzCondition::kOk;
  return result;
}

HertzResult CalcWheelRailHertz(double rolling_radius_m, double contact_angle_rad,
                               double wheel_transverse_radius_m, double rail_transverse_radius_m,
                               double normal_force_n, double youngs_modulus_pa,
                               double poisson_ratio) {
  if (!(rolling_radius_m > 0) || !(std::abs(contact_angle_rad) < 0.5 * std::numbers::pi) ||
      std::isnan(wheel_transverse_radius_m) || std::isnan(rail_transverse_radius_m) ||
      wheel_transverse_radius_m == 0 || rail_transverse_radius_m == 0 ||
      !(poisson_ratio >= 0 && poisson_ratio < 0.5)) {
    return {};
  }
  const double a = 0.5 * std::cos(contact_angle_rad) / rolling_radius_m;  // Meusnier
  const double b = 0.5 * (1.0 / wheel_transverse_radius_m + 1.0 / rail_transverse_radius_m);
  const double e_star =
      EffectiveModulus(youngs_modulus_pa, poisson_ratio, youngs_modulus_pa, poisson_ratio);
  return CalcHertzFromCurvatures(a, b, normal_force_n, e_star);
}

}  // namespace wheelwear::contact
