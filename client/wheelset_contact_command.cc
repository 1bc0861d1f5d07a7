// wheelwear wheelset-contact: both wheels of a wheelset at a prescribed position. One request,
// answered by the daemon's EvaluateWheelsetContact when one is named (--server or
// $WHEELWEAR_SERVER) and by the same function in process otherwise.
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <google/protobuf/util/json_util.h>

#include "api/profiles.h"
#include "api/wheelset_contact.h"
#include "client/call.h"
#include "client/cli.h"

namespace wheelwear::client {
namespace {

namespace v1 = wheelwear::v1;

struct WheelsetContactOptions : WheelsetOptions {
  std::optional<double> flange_back_y_m, profile_smoothing_m, pitch_rate, mu, shear_modulus_pa,
      poisson;
  double shift_m = 0, yaw_rad = 0, vertical_load_n = 0, speed_m_per_s = 0;
  std::string contact_model = "hertz";
  std::string creep_model = "exact";
  std::string format = "text";
};

v1::EvaluateWheelsetContactRequest Request(const WheelsetContactOptions& o, bool local) {
  v1::EvaluateWheelsetContactRequest r;
  o.SetProfiles(local, r.mutable_left_wheel(), r.mutable_right_wheel(), r.mutable_left_rail(),
                r.mutable_right_rail());
  *r.mutable_track() = o.Track();
  if (o.flange_back_y_m) r.set_flange_back_y_m(*o.flange_back_y_m);
  if (o.profile_smoothing_m) r.set_profile_smoothing_m(*o.profile_smoothing_m);
  r.set_shift_m(o.shift_m);
  r.set_yaw_rad(o.yaw_rad);
  r.set_vertical_load_n(o.vertical_load_n);
  r.set_speed_m_per_s(o.speed_m_per_s);
  if (o.pitch_rate) r.set_pitch_rate_rad_per_s(*o.pitch_rate);
  if (o.mu) r.set_friction_coefficient(*o.mu);
  if (o.shear_modulus_pa) r.set_shear_modulus_pa(*o.shear_modulus_pa);
  if (o.poisson) r.set_poisson_ratio(*o.poisson);
  r.set_creep_force_model(o.creep_model == "fastsim" ? v1::CREEP_FORCE_MODEL_FASTSIM
                                                     : v1::CREEP_FORCE_MODEL_FASTSIM_EXACT);
  r.set_contact_model(o.contact_model == "kik-piotrowski" ? v1::CONTACT_MODEL_KIK_PIOTROWSKI
                                                          : v1::CONTACT_MODEL_HERTZ);
  return r;
}

void PrintText(const v1::EvaluateWheelsetContactResponse& r) {
  std::printf("roll %.6f rad, axle %.4f mm from its centred height, pitch rate %.4f rad/s\n",
              r.roll_rad(), r.vertical_m() * 1e3, r.pitch_rate_rad_per_s());
  for (const auto* w : {&r.left(), &r.right()}) {
    std::printf("%s wheel: vertical %.1f N, lateral %.1f N, approach %.4f mm\n",
                w == &r.left() ? "left" : "right", w->vertical_force_n(), w->lateral_force_n(),
                w->approach_m() * 1e3);
    std::printf(
        "  track_y_mm wheel_y_mm angle_deg      N_n   creep_x   creep_y spin_1pm     fx_n     fy_n"
        "  p_max_mpa slip flags\n");
    for (const auto& p : w->patches()) {
      std::string flags;
      for (const auto& f : p.flags()) flags += (flags.empty() ? "" : ",") + f;
      std::printf("  %10.3f %10.3f %9.3f %8.1f %9.2e %9.2e %8.4f %8.1f %8.1f %10.1f %4.2f %s\n",
                  p.track_lateral_m() * 1e3, p.wheel_lateral_m() * 1e3,
                  p.contact_angle_rad() * 180 / 3.141592653589793, p.normal_force_n(),
                  p.creepage().longitudinal(), p.creepage().lateral(), p.creepage().spin_per_m(),
                  p.fx_n(), p.fy_n(), p.max_pressure_pa() / 1e6, p.slip_area_fraction(),
                  flags.c_str());
    }
  }
}

void RunWheelsetContact(const WheelsetContactOptions& o, const GlobalOptions& global) {
  const v1::EvaluateWheelsetContactRequest request = Request(o, !DaemonNamed(global.server));
  const auto response = CallOrLocal(
      global, &v1::Wheelwear::Stub::EvaluateWheelsetContact, request,
      [](const v1::EvaluateWheelsetContactRequest& r, v1::EvaluateWheelsetContactResponse* out) {
        return api::EvaluateWheelsetContact(r, api::BuiltinProfiles(), out);
      });
  if (o.format == "json") {
    google::protobuf::util::JsonPrintOptions options;
    options.preserve_proto_field_names = true;
    options.always_print_primitive_fields = true;
    std::string text;
    (void)google::protobuf::util::MessageToJsonString(response, &text, options);
    std::cout << text << "\n";
  } else {
    PrintText(response);
  }
}

}  // namespace

void RegisterWheelsetContactCommand(CLI::App& app, const GlobalOptions& global) {
  auto o = std::make_shared<WheelsetContactOptions>();
  auto* cmd = app.add_subcommand(
      "wheelset-contact",
      "Evaluate both wheels of a wheelset at a given shift and yaw: every contact patch's load, "
      "creepages and creep forces (through the daemon when --server is given)");
  AddWheelsetOptions(cmd, o.get());
  cmd->add_option("--flange-back-y-m", o->flange_back_y_m,
                  "where the flange back lies in the wheel profile's frame (m; default its "
                  "innermost point)");
  cmd->add_option("--profile-smoothing-m", o->profile_smoothing_m,
                  "cutoff wavelength of the profiles' smoothing (m; 0: the points as given, as "
                  "CONTACT takes them; default 0.004)");
  cmd->add_option("--shift-m", o->shift_m, "lateral shift of the wheelset, > 0 to the left (m)")
      ->required();
  cmd->add_option("--yaw-rad", o->yaw_rad, "yaw, > 0 anticlockwise seen from above (rad)")
      ->capture_default_str();
  cmd->add_option("--vertical-load-n", o->vertical_load_n,
                  "vertical load each wheel is pressed onto its rail with (N)")
      ->required();
  cmd->add_option("--speed-m-per-s", o->speed_m_per_s, "running speed (m/s)")->required();
  cmd->add_option("--pitch-rate-rad-per-s", o->pitch_rate,
                  "the wheels' rotation rate, > 0 rolling forward (default V / nominal radius)");
  cmd->add_option("--mu", o->mu, "friction coefficient (default 0.5)");
  cmd->add_option("--shear-modulus-pa", o->shear_modulus_pa, "shear modulus G (default steel)");
  cmd->add_option("--poisson", o->poisson, "Poisson's ratio (default 0.3)");
  cmd->add_option("--contact-model", o->contact_model,
                  "hertz, or kik-piotrowski (non-Hertzian patches from the profiles' separation)")
      ->check(CLI::IsMember({"hertz", "kik-piotrowski"}))
      ->capture_default_str();
  cmd->add_option("--creep-model", o->creep_model,
                  "exact (FASTSIM's totals corrected to Kalker's exact theory) or fastsim (as "
                  "the thesis)")
      ->check(CLI::IsMember({"exact", "fastsim"}))
      ->capture_default_str();
  cmd->add_option("--format", o->format, "text or json")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  cmd->footer(
      "Frames: x forward, y to the left, z up. Forces are those the rail exerts on the wheel,\n"
      "in each patch's contact plane (Kalker's signs). Example, the thesis' wheelset 8 mm to\n"
      "the left, yawed 5 mrad, on its flange:\n"
      "  wheelwear wheelset-contact --shift-m 0.008 --yaw-rad 0.005 --vertical-load-n 60000 \\\n"
      "    --speed-m-per-s 20 --format json");
  cmd->callback([o, &global]() { o->RunInOptionWords([&] { RunWheelsetContact(*o, global); }); });
}

}  // namespace wheelwear::client
