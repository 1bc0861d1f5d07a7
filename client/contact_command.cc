// wheelwear contact: one Hertz + FASTSIM evaluation, and on request Kalker's exact theory on
// the same patch beside it. One request, answered by the daemon's EvaluateContact when one is
// named (--server or $WHEELWEAR_SERVER) and by the same function in process otherwise.
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "api/contact.h"
#include "client/call.h"
#include "client/cli.h"
#include "client/contact_output.h"

namespace wheelwear::client {
namespace {

namespace v1 = wheelwear::v1;

struct ContactOptions {
  double normal_force_n = 0;
  std::optional<double> mu, shear_modulus_pa, poisson;
  double creep_x = 0, creep_y = 0, spin_per_m = 0;
  std::optional<double> a_m, b_m, rolling_radius_m, wheel_transverse_radius_m,
      rail_transverse_radius_m;
  std::string grid = "20x20";
  std::string bound = "parabolic";
  std::string creep_model = "exact";
  double contact_angle_deg = 0;
  bool json = false;
  std::string map_path;
  int exact = 0;  // elements across the shorter axis for the exact theory; 0: not solved
};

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

v1::EvaluateContactRequest Request(const ContactOptions& o) {
  v1::EvaluateContactRequest r;
  r.set_normal_force_n(o.normal_force_n);
  if (o.mu) r.set_friction_coefficient(*o.mu);
  r.set_creep_x(o.creep_x);
  r.set_creep_y(o.creep_y);
  r.set_spin_per_m(o.spin_per_m);
  if (o.shear_modulus_pa) r.set_shear_modulus_pa(*o.shear_modulus_pa);
  if (o.poisson) r.set_poisson_ratio(*o.poisson);
  int nx = 0, ny = 0;
  if (!ParseGrid(o.grid, &nx, &ny) || nx < 1 || ny < 1) {
    throw CommandError{kExitUsage, "--grid: expected NXxNY such as 20x20 (got " + o.grid + ")"};
  }
  r.set_grid_nx(static_cast<uint32_t>(nx));
  r.set_grid_ny(static_cast<uint32_t>(ny));
  r.set_bound(o.bound == "elliptic" ? v1::TRACTION_BOUND_ELLIPTIC : v1::TRACTION_BOUND_PARABOLIC);
  r.set_creep_force_model(o.creep_model == "fastsim" ? v1::CREEP_FORCE_MODEL_FASTSIM
                                                     : v1::CREEP_FORCE_MODEL_FASTSIM_EXACT);
  if (o.a_m || o.b_m) {
    r.mutable_ellipse()->set_a_m(o.a_m.value_or(0));
    r.mutable_ellipse()->set_b_m(o.b_m.value_or(0));
  } else if (o.rolling_radius_m || o.wheel_transverse_radius_m || o.rail_transverse_radius_m) {
    if (!(std::abs(o.contact_angle_deg) < 85.9)) {  // 1.5 rad, as the API checks it
      throw CommandError{kExitUsage, "--contact-angle-deg: must be within +/-85.9 deg (got " +
                                         std::to_string(o.contact_angle_deg) + ")"};
    }
    v1::HertzInput* h = r.mutable_hertz();
    h->set_rolling_radius_m(o.rolling_radius_m.value_or(0));
    h->set_wheel_transverse_radius_m(o.wheel_transverse_radius_m.value_or(0));
    h->set_rail_transverse_radius_m(o.rail_transverse_radius_m.value_or(0));
    h->set_contact_angle_rad(o.contact_angle_deg * 3.141592653589793 / 180.0);
  }
  r.set_with_cells(!o.map_path.empty());
  if (o.exact < 0) {
    throw CommandError{
        kExitUsage, "--exact: must be 0 or 2-100 elements (got " + std::to_string(o.exact) + ")"};
  }
  r.set_exact_elements_across(static_cast<uint32_t>(o.exact));
  return r;
}

void RunContact(const ContactOptions& o, const GlobalOptions& global) {
  const v1::EvaluateContactRequest request = Request(o);
  const v1::EvaluateContactResponse response =
      CallOrLocal(global, &v1::Wheelwear::Stub::EvaluateContact, request, api::EvaluateContact);
  if (!o.map_path.empty()) {
    std::string error;
    if (!WriteSvg(ContactMapFigure(request, response), o.map_path, &error)) {
      throw CommandError{kExitUsage, error};
    }
  }
  if (o.json) {
    std::cout << ContactToJson(response).dump() << "\n";
  } else {
    std::cout << ContactToTable(request, response);
  }
}

}  // namespace

void RegisterContactCommand(CLI::App& app, const GlobalOptions& global) {
  auto o = std::make_shared<ContactOptions>();
  auto* cmd = app.add_subcommand(
      "contact",
      "Evaluate one wheel/rail contact: Hertz patch, Kalker's coefficients, FASTSIM creep forces "
      "and where in the patch the frictional work is done");
  cmd->add_option("--normal-force-n", o->normal_force_n, "normal force (N)")->required();
  cmd->add_option("--mu", o->mu, "friction coefficient (default 0.5)");
  cmd->add_option("--creep-x", o->creep_x, "longitudinal creepage xi")->capture_default_str();
  cmd->add_option("--creep-y", o->creep_y, "lateral creepage eta")->capture_default_str();
  cmd->add_option("--spin-per-m", o->spin_per_m, "spin creepage phi (1/m)")->capture_default_str();
  cmd->add_option("--shear-modulus-pa", o->shear_modulus_pa,
                  "shear modulus G (Pa); default steel's, E = 30e6 psi with nu = 0.3");
  cmd->add_option("--poisson", o->poisson, "Poisson's ratio (default 0.3)");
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
  CLI::Option* a = cmd->add_option("--a-m", o->a_m, "semi-axis in the rolling direction (m)");
  CLI::Option* b = cmd->add_option("--b-m", o->b_m, "lateral semi-axis (m)");
  // The patch is given one way or the other.
  for (CLI::Option* hertz :
       {cmd->add_option("--rolling-radius-m", o->rolling_radius_m, "wheel rolling radius (m)"),
        cmd->add_option(
            "--wheel-transverse-radius-m", o->wheel_transverse_radius_m,
            "wheel profile radius at the contact (m); negative where the wheel is concave"),
        cmd->add_option("--rail-transverse-radius-m", o->rail_transverse_radius_m,
                        "rail head radius at the contact (m)")}) {
    hertz->excludes(a)->excludes(b);
  }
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
  cmd->callback([o, &global]() { RunContact(*o, global); });
}

}  // namespace wheelwear::client
