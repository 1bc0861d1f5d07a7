// wheelwear contact: one Hertz + FASTSIM evaluation, locally, and on request Kalker's exact
// theory on the same patch beside it.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "client/cli.h"
#include "client/contact_output.h"
#include "sim/contact/evaluate.h"
#include "sim/contact/exact_rolling.h"
#include "sim/core/units.h"

namespace wheelwear::client {
namespace {

struct ContactOptions {
  contact::ContactCase c;
  std::string grid = "20x20";
  std::string bound = "parabolic";
  std::string creep_model = "exact";
  double contact_angle_deg = 0;
  bool json = false;
  std::string map_path;
  int exact = 0;  // elements across the shorter axis for the exact theory; 0: not solved
};

// The exact theory's solves grow as the square of the grid: at most this many elements in the
// finer of its two grids (about 10 s on one core here).
constexpr int kMaxExactCells = 20000;

// Kalker's exact theory on the evaluation's ellipse, beside FASTSIM: its forces extrapolated
// from o.exact and twice as many elements across.
nlohmann::json ExactToJson(const contact::ContactCase& c, const contact::ContactEvaluation& e,
                           const contact::FastsimField& field, int across) {
  const contact::FastsimInput in = contact::RollingOf(c, e);
  const contact::ExactRollingGrid grid = contact::SquareGrid(e.a_m, e.b_m, across);
  if (4.0 * grid.nx * grid.ny > kMaxExactCells) {
    throw CommandError{kExitUsage, "--exact: " + std::to_string(across) +
                                       " elements across this patch make a grid of " +
                                       std::to_string(4 * grid.nx * grid.ny) +
                                       " elements; at most " + std::to_string(kMaxExactCells)};
  }
  const contact::ExtrapolatedRolling x = contact::SolveExactRollingExtrapolated(in, grid);
  if (!x.converged) {
    throw CommandError{kExitUsage, "--exact: the exact theory's solve did not converge"};
  }
  const double mu_n = c.friction_coefficient * c.normal_force_n;
  const contact::FastsimTotals& f = field.totals;
  return {
      {"fx_n", x.totals.fx_n},
      {"fy_n", x.totals.fy_n},
      {"mz_n_m", x.totals.mz_n_m},
      {"work_global_n", x.totals.work_global_n},
      {"slip_area_fraction", x.slip_area_fraction},
      {"elements_across", across},
      {"refinement", x.refinement},
      {"fastsim_force_error", std::hypot(f.fx_n - x.totals.fx_n, f.fy_n - x.totals.fy_n) / mu_n}};
}

bool ParseGrid(const std::string& text, int* nx, int* ny) {
  const auto x = text.find_first_of("xX");
  if (x == std::string::npos) return false;
  try {
    size_t used = 0;
    *nx = std::stoi(text.substr(0, x), &used);
    if (used != x) return false;
    const std::string rest = text.substr(x + 1);
    *ny = std::stoi(rest, &used);
    return used == rest.size();
  } catch (const std::exception&) {
    return false;
  }
}

void RunContact(const ContactOptions& o) {
  contact::ContactCase c = o.c;
  if (!(o.exact == 0 || (o.exact >= 2 && o.exact <= 100))) {
    throw CommandError{
        kExitUsage, "--exact: must be 0 or 2-100 elements (got " + std::to_string(o.exact) + ")"};
  }
  if (!ParseGrid(o.grid, &c.grid_nx, &c.grid_ny)) {
    throw CommandError{kExitUsage, "--grid: expected NXxNY such as 20x20 (got " + o.grid + ")"};
  }
  c.bound = o.bound == "elliptic" ? contact::TractionBound::kElliptic
                                  : contact::TractionBound::kParabolic;
  c.correction = o.creep_model == "fastsim" ? contact::FastsimCorrection::kNone
                                            : contact::FastsimCorrection::kExact;
  if (!(std::abs(o.contact_angle_deg) < 85.9)) {  // 1.5 rad, as ValidateContactCase
    throw CommandError{kExitUsage, "--contact-angle-deg: must be within +/-85.9 deg (got " +
                                       std::to_string(o.contact_angle_deg) + ")"};
  }
  c.contact_angle_rad = o.contact_angle_deg * units::kPi / 180.0;
  if (auto error = contact::ValidateContactCase(c)) {
    throw CommandError{kExitUsage, "invalid contact case: " + *error};
  }
  contact::FastsimField field(c.grid_nx, c.grid_ny);
  const contact::ContactEvaluation e = contact::EvaluateContact(c, &field);
  if (e.hertz != contact::HertzCondition::kOk) {
    throw CommandError{kExitUsage, std::string("no Hertz solution: ") + contact::Describe(e.hertz)};
  }
  const nlohmann::json exact = o.exact > 0 ? ExactToJson(c, e, field, o.exact) : nlohmann::json();
  if (!o.map_path.empty()) {
    std::string error;
    if (!WriteSvg(ContactMapFigure(c, e, field), o.map_path, &error)) {
      throw CommandError{kExitUsage, error};
    }
  }
  if (o.json) {
    nlohmann::json j = ContactToJson(c, e, field);
    if (o.exact > 0) j["exact"] = exact;
    std::cout << j.dump() << "\n";
  } else {
    std::cout << ContactToTable(c, e, field);
    if (o.exact > 0) {
      std::printf(
          "exact theory (Kalker, half-space; %d and %d elements across, extrapolated):\n"
          "  Fx %.6g N  Fy %.6g N  Mz %.6g N m  slip area %.3f\n"
          "  FASTSIM's force error %.4f mu N (the extrapolation's last step %.4f mu N)\n",
          o.exact, 2 * o.exact, exact["fx_n"].get<double>(), exact["fy_n"].get<double>(),
          exact["mz_n_m"].get<double>(), exact["slip_area_fraction"].get<double>(),
          exact["fastsim_force_error"].get<double>(), exact["refinement"].get<double>());
    }
  }
}

}  // namespace

void RegisterContactCommand(CLI::App& app) {
  auto o = std::make_shared<ContactOptions>();
  auto* cmd = app.add_subcommand(
      "contact",
      "Evaluate one wheel/rail contact: Hertz patch, Kalker's coefficients, FASTSIM creep forces "
      "and where in the patch the frictional work is done");
  cmd->add_option("--normal-force-n", o->c.normal_force_n, "normal force (N)")->required();
  cmd->add_option("--mu", o->c.friction_coefficient, "friction coefficient")->capture_default_str();
  cmd->add_option("--creep-x", o->c.creep_x, "longitudinal creepage xi")->capture_default_str();
  cmd->add_option("--creep-y", o->c.creep_y, "lateral creepage eta")->capture_default_str();
  cmd->add_option("--spin-per-m", o->c.spin_per_m, "spin creepage phi (1/m)")
      ->capture_default_str();
  cmd->add_option("--shear-modulus-pa", o->c.shear_modulus_pa,
                  "shear modulus G (Pa); default steel, E = 30e6 psi, nu = 0.3")
      ->capture_default_str();
  cmd->add_option("--poisson", o->c.poisson_ratio, "Poisson's ratio")->capture_default_str();
  cmd->add_option("--grid", o->grid, "FASTSIM cells per strip x strips, NXxNY")
      ->capture_default_str();
  cmd->add_option("--bound", o->bound,
                  "traction bound: parabolic (Kalker's FASTSIM) or elliptic (mu x Hertz pressure)")
      ->check(CLI::IsMember({"parabolic", "elliptic"}))
      ->capture_default_str();
  cmd->add_option("--creep-model", o->creep_model,
                  "exact (FASTSIM's totals corrected to Kalker's exact theory) or fastsim (as "
                  "the thesis)")
      ->check(CLI::IsMember({"exact", "fastsim"}))
      ->capture_default_str();
  cmd->add_option("--a-m", o->c.a_m, "semi-axis in the rolling direction (m)");
  cmd->add_option("--b-m", o->c.b_m, "lateral semi-axis (m)");
  cmd->add_option("--rolling-radius-m", o->c.rolling_radius_m, "wheel rolling radius (m)");
  cmd->add_option("--wheel-transverse-radius-m", o->c.wheel_transverse_radius_m,
                  "wheel profile radius at the contact (m); negative where the wheel is concave");
  cmd->add_option("--rail-transverse-radius-m", o->c.rail_transverse_radius_m,
                  "rail head radius at the contact (m)");
  cmd->add_option("--contact-angle-deg", o->contact_angle_deg,
                  "contact angle (the normal's inclination; 0 on the tread, ~70 on a flange): "
                  "the wheel's rolling curvature is cos(angle) / rolling radius")
      ->capture_default_str();
  cmd->add_option("--exact", o->exact,
                  "also solve Kalker's exact theory of rolling on the same ellipse, with N and 2N "
                  "square elements across its shorter axis (extrapolated; 20 takes about a "
                  "second), and report its forces and FASTSIM's error against them");
  cmd->add_flag("--json", o->json, "one JSON object instead of the table");
  cmd->add_option("--map", o->map_path,
                  "write an SVG of the slip/adhesion region and the work distribution "
                  "(thesis Figs. 17-18)");
  cmd->footer(
      "Give the patch either as --a-m and --b-m, or by the Hertz data --rolling-radius-m,\n"
      "--wheel-transverse-radius-m and --rail-transverse-radius-m (E = 2 G (1 + nu)).\n"
      "Signs are Kalker's: creepages of the wheel relative to the rail, forces exerted by the\n"
      "rail on the wheel, so that Fx = -G c^2 C11 xi in the linear limit (c^2 = a b).\n"
      "Work is per unit distance rolled, in N (= J/m); strips carry K-hat (4.12) so that they\n"
      "add up to the global work (4.7).\n"
      "Example (thesis Fig. 17, 10,000 lb, mu 0.6, a/b = 2):\n"
      "  wheelwear contact --normal-force-n 44482 --mu 0.6 --creep-x 0.0019 --creep-y 0.0011 \\\n"
      "    --spin-per-m 0.4724 --a-m 0.008 --b-m 0.004 --map fig17.svg");
  cmd->callback([o]() { RunContact(*o); });
}

}  // namespace wheelwear::client
