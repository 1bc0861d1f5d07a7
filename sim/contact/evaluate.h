// One contact evaluation as the CLI's `contact` command and the daemon's EvaluateContact RPC
// offer it: the patch (given, or from Hertz), Kalker's coefficients and FASTSIM with its local
// outputs. Input is validated first; messages name the field and the reason.
#pragma once

#include <optional>
#include <string>

#include "sim/contact/fastsim.h"
#include "sim/contact/hertz.h"
#include "sim/core/constants.h"

namespace wheelwear::contact {

struct ContactCase {
  double normal_force_n = 0;
  double friction_coefficient = 0.5;
  double creep_x = 0;
  double creep_y = 0;
  double spin_per_m = 0;
  // Steel, E = 30e6 psi and nu = 0.3 (docs/model.md): G = E / (2 (1 + nu)).
  double shear_modulus_pa = constants::kSteelShearModulus_pa;
  double poisson_ratio = constants::kSteelPoissonRatio;
  int grid_nx = 20;
  int grid_ny = 20;
  TractionBound bound = TractionBound::kParabolic;
  FastsimCorrection correction = FastsimCorrection::kExact;

  // Either the semi-axes, or the Hertz data (then E = 2 G (1 + nu), both bodies alike).
  std::optional<double> a_m;
  std::optional<double> b_m;
  std::optional<double> rolling_radius_m;
  double contact_angle_rad = 0;  // for the wheel's rolling curvature, cos(delta) / r
  std::optional<double> wheel_transverse_radius_m;  // negative where the wheel is concave
  std::optional<double> rail_transverse_radius_m;
};

// Upper limits that keep one evaluation bounded in time and memory.
inline constexpr int kMaxGridCells = 1000;
// Limits on the creepages' size that keep FASTSIM's tractions finite.
inline constexpr double kMaxCreepage = 1e3;
inline constexpr double kMaxSpin_per_m = 1e4;

// Empty when the case is valid; otherwise "field: reason (got value)".
std::optional<std::string> ValidateContactCase(const ContactCase& c);

struct ContactEvaluation {
  HertzCondition hertz = HertzCondition::kOk;  // kOk also when the semi-axes were given
  double a_m = 0;
  double b_m = 0;
  double p0_pa = 0;  // Hertz peak pressure 3N/(2 pi a b)
  // The field holds the totals, work, K-hat, slip fraction and strips.
};

// Evaluates a valid case (ValidateContactCase first) into `field`, which must have the case's
// grid. When Hertz fails (conformal contact) `hertz` says why and `field` is left untouched.
ContactEvaluation EvaluateContact(const ContactCase& c, FastsimField* field);

// The rolling FASTSIM evaluates: the case's load, friction, creepages and material on the
// evaluation's ellipse.
FastsimInput RollingOf(const ContactCase& c, const ContactEvaluation& e);

}  // namespace wheelwear::contact
