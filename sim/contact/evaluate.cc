#include "sim/contact/evaluate.h"

#include <cmath>
#include <numbers>

#include "sim/contact/exact_correction.h"
#include "sim/core/field_error.h"

namespace wheelwear::contact {

std::optional<std::string> ValidateContactCase(const ContactCase& c) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(c.normal_force_n)) {
    return FieldError("normal_force_n", "must be positive", c.normal_force_n);
  }
  if (!positive(c.friction_coefficient) || c.friction_coefficient > 5) {
    return FieldError("friction_coefficient", "must be in (0, 5]", c.friction_coefficient);
  }
  // A creepage is slip over rolling speed: far beyond 1 there is no rolling, and near the largest
  // double FASTSIM's tractions overflow.
  auto bounded = [](double v, double limit) { return std::isfinite(v) && std::abs(v) <= limit; };
  if (!bounded(c.creep_x, kMaxCreepage)) {
    return FieldError("creep_x", "must be finite and at most 1e3 in size", c.creep_x);
  }
  if (!bounded(c.creep_y, kMaxCreepage)) {
    return FieldError("creep_y", "must be finite and at most 1e3 in size", c.creep_y);
  }
  if (!bounded(c.spin_per_m, kMaxSpin_per_m)) {
    return FieldError("spin_per_m", "must be finite and at most 1e4 1/m in size", c.spin_per_m);
  }
  if (!positive(c.shear_modulus_pa)) {
    return FieldError("shear_modulus_pa", "must be positive", c.shear_modulus_pa);
  }
  if (!(c.poisson_ratio >= 0 && c.poisson_ratio < 0.5)) {
    return FieldError("poisson_ratio", "must be in [0, 0.5)", c.poisson_ratio);
  }
  if (c.grid_nx < 1 || c.grid_nx > kMaxGridCells) {
    return FieldError("grid_nx", "must be from 1 to " + std::to_string(kMaxGridCells), c.grid_nx);
  }
  if (c.grid_ny < 1 || c.grid_ny > kMaxGridCells) {
    return FieldError("grid_ny", "must be from 1 to " + std::to_string(kMaxGridCells), c.grid_ny);
  }
  // The exact correction is made per grid, with FASTSIM on each of its nodes.
  if (c.correction == FastsimCorrection::kExact && c.grid_nx * c.grid_ny > kMaxCorrectedGridCells) {
    return "grid_nx, grid_ny: at most " + std::to_string(kMaxCorrectedGridCells) +
           " cells with FASTSIM corrected to the exact theory (got " +
           std::to_string(c.grid_nx * c.grid_ny) + "; the uncorrected model takes up to " +
           std::to_string(kMaxGridCells) + " x " + std::to_string(kMaxGridCells) + ")";
  }
  const bool axes = c.a_m || c.b_m;
  const bool hertz =
      c.rolling_radius_m || c.wheel_transverse_radius_m || c.rail_transverse_radius_m;
  if (axes && hertz) {
    return std::string("patch: give either a_m and b_m, or the Hertz radii, not both");
  }
  if (axes) {
    if (!c.a_m) return std::string("a_m: missing (b_m is given)");
    if (!c.b_m) return std::string("b_m: missing (a_m is given)");
    if (!positive(*c.a_m)) return FieldError("a_m", "must be positive", *c.a_m);
    if (!positive(*c.b_m)) return FieldError("b_m", "must be positive", *c.b_m);
    const double ratio = *c.a_m / *c.b_m;
    if (ratio < 1e-3 || ratio > 1e3) {
      return FieldError("a_m", "a_m / b_m must be in [1e-3, 1e3]", ratio);
    }
    return std::nullopt;
  }
  if (!hertz) {
    return std::string(
        "patch: give a_m and b_m, or rolling_radius_m, wheel_transverse_radius_m and "
        "rail_transverse_radius_m");
  }
  if (!c.rolling_radius_m) return std::string("rolling_radius_m: missing");
  if (!c.wheel_transverse_radius_m) return std::string("wheel_transverse_radius_m: missing");
  if (!c.rail_transverse_radius_m) return std::string("rail_transverse_radius_m: missing");
  if (!positive(*c.rolling_radius_m)) {
    return FieldError("rolling_radius_m", "must be positive", *c.rolling_radius_m);
  }
  if (std::isnan(*c.wheel_transverse_radius_m) || *c.wheel_transverse_radius_m == 0) {
    return FieldError("wheel_transverse_radius_m", "must be non-zero",
                      *c.wheel_transverse_radius_m);
  }
  if (std::isnan(*c.rail_transverse_radius_m) || *c.rail_transverse_radius_m == 0) {
    return FieldError("rail_transverse_radius_m", "must be non-zero", *c.rail_transverse_radius_m);
  }
  // The wheel's rolling curvature is cos(delta) / r (Meusnier): it must stay positive.
  if (!(std::abs(c.contact_angle_rad) < 1.5)) {
    return FieldError("contact_angle_rad", "must be within +/-1.5 rad (86 deg)",
                      c.contact_angle_rad);
  }
  return std::nullopt;
}

ContactEvaluation EvaluateContact(const ContactCase& c, FastsimField* field) {
  ContactEvaluation out;
  if (c.a_m && c.b_m) {
    out.a_m = *c.a_m;
    out.b_m = *c.b_m;
  } else {
    const double youngs = 2.0 * c.shear_modulus_pa * (1.0 + c.poisson_ratio);
    const HertzResult h =
        CalcWheelRailHertz(*c.rolling_radius_m, c.contact_angle_rad, *c.wheel_transverse_radius_m,
                           *c.rail_transverse_radius_m, c.normal_force_n, youngs, c.poisson_ratio);
    out.hertz = h.condition;
    if (!h.ok()) return out;
    out.a_m = h.patch.a_m;
    out.b_m = h.patch.b_m;
  }
  out.p0_pa = 3.0 * c.normal_force_n / (2.0 * std::numbers::pi * out.a_m * out.b_m);
  Fastsim(c.grid_nx, c.grid_ny).CalcField(RollingOf(c, out), field);
  return out;
}

FastsimInput RollingOf(const ContactCase& c, const ContactEvaluation& e) {
  FastsimInput in;
  in.a_m = e.a_m;
  in.b_m = e.b_m;
  in.normal_force_n = c.normal_force_n;
  in.friction_coefficient = c.friction_coefficient;
  in.creep_x = c.creep_x;
  in.creep_y = c.creep_y;
  in.spin_per_m = c.spin_per_m;
  in.shear_modulus_pa = c.shear_modulus_pa;
  in.poisson_ratio = c.poisson_ratio;
  in.bound = c.bound;
  in.correction = c.correction;
  return in;
}

}  // namespace wheelwear::contact
