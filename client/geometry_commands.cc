// Local geometry tools: wheelwear geometry, wheelwear conicity, wheelwear profiles builtin|show.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "api/profiles.h"
#include "client/cli.h"
#include "client/svg_plot.h"
#include "sim/core/units.h"
#include "sim/geometry/wheelset_geometry.h"
#include "sim/profile/builtin.h"
#include "sim/profile/formats.h"
#include "sim/profile/measures.h"

namespace wheelwear::client {
namespace {

using nlohmann::json;

}  // namespace

// A built-in name or a file in the text format.
profile::Profile LoadProfile(const std::string& name_or_file, profile::ProfileKind kind,
                             const std::string& what) {
  if (auto p = profile::BuiltinProfile(name_or_file)) {
    if (p->kind != kind) {
      throw CommandError{kExitUsage, what + ": " + name_or_file + " is a " +
                                         profile::KindName(p->kind) + " profile, not a " +
                                         profile::KindName(kind)};
    }
    return *p;
  }
  wheelwear::v1::Profile read;
  const Status s = api::ReadProfileFile(name_or_file, api::KindToProto(kind), name_or_file, &read);
  if (!s.ok()) throw CommandError{kExitUsage, what + ": " + s.message()};
  return api::ProfileFromProto(read, kind);
}

namespace {

struct GeometryOptionsCli : WheelsetOptions {
  std::optional<double> left_radius_m, right_radius_m;
  double max_shift_m = 0.015;
  double shift_step_m = 1e-4;
  double smooth_mm = 4.0;
  bool no_roll = false;
  std::string format = "csv";
  std::string plot;
};

geometry::TrackSetup Setup(const GeometryOptionsCli& o) {
  // The thesis' US set-up, or EN 15302's European one.
  geometry::TrackSetup t =
      o.setup == "en" ? geometry::EuropeanTrackSetup() : geometry::TrackSetup{};
  if (o.cant_rad) t.rail_cant_rad = *o.cant_rad;
  if (o.gauge_m) t.rail_gauge_m = *o.gauge_m;
  if (o.gauge_depth_m) t.gauge_depth_m = *o.gauge_depth_m;
  if (o.flange_back_m) t.flange_back_distance_m = *o.flange_back_m;
  if (o.radius_m) t.left_nominal_radius_m = t.right_nominal_radius_m = *o.radius_m;
  if (o.left_radius_m) t.left_nominal_radius_m = *o.left_radius_m;
  if (o.right_radius_m) t.right_nominal_radius_m = *o.right_radius_m;
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!(std::abs(t.rail_cant_rad) < 0.2)) {
    throw CommandError{kExitUsage, "--cant-rad: must be within +/-0.2 rad"};
  }
  if (!positive(t.rail_gauge_m) || t.rail_gauge_m > 2.0) {
    throw CommandError{kExitUsage, "--rail-gauge-m: must be in (0, 2] m"};
  }
  if (!positive(t.flange_back_distance_m) || t.flange_back_distance_m >= t.rail_gauge_m) {
    throw CommandError{kExitUsage,
                       "--flange-back-distance-m: must be positive and below the gauge"};
  }
  if (!positive(t.left_nominal_radius_m) || !positive(t.right_nominal_radius_m) ||
      t.left_nominal_radius_m > 1.0 || t.right_nominal_radius_m > 1.0) {
    throw CommandError{kExitUsage, "--nominal-radius-m: must be in (0, 1] m"};
  }
  if (!(t.gauge_depth_m >= 0 && t.gauge_depth_m < 0.05)) {
    throw CommandError{kExitUsage, "--gauge-depth-m: must be in [0, 0.05) m"};
  }
  return t;
}

json PointJson(const geometry::SideContact& s) {
  json j = {{"rolling_radius_m", s.main.rolling_radius_m},
            {"contact_angle_rad", s.main.contact_angle_rad},
            {"wheel_y_m", s.main.wheel_y_m},
            {"rail_y_m", s.main.rail_y_m},
            {"wheel_transverse_radius_m", std::isfinite(s.main.wheel_transverse_radius_m)
                                              ? json(s.main.wheel_transverse_radius_m)
                                              : json(nullptr)},
            {"rail_transverse_radius_m", std::isfinite(s.main.rail_transverse_radius_m)
                                             ? json(s.main.rail_transverse_radius_m)
                                             : json(nullptr)},
            {"tape_line_distance_m", s.main.tape_line_distance_m},
            {"flange_contact", s.main.flange_contact},
            {"two_point", s.two_point}};
  if (s.two_point) {
    j["second"] = {{"rolling_radius_m", s.others[0].rolling_radius_m},
                   {"contact_angle_rad", s.others[0].contact_angle_rad},
                   {"wheel_y_m", s.others[0].wheel_y_m},
                   {"rail_y_m", s.others[0].rail_y_m},
                   {"gap_m", s.others[0].gap_m}};
  }
  return j;
}

Figure GeometryFigure(const geometry::ContactTable& t, const std::string& title) {
  Figure f;
  f.title = title;
  f.columns = 2;
  auto series = [&](const char* name, const char* color, auto value, bool dashed = false) {
    Series s{name, color, {}, {}, dashed};
    for (const auto& r : t.rows()) {
      s.x.push_back(r.y_w_m * 1e3);
      s.y.push_back(value(r));
    }
    return s;
  };
  Panel wheel{"Contact position on the wheel (Fig. 8)",
              "wheelset lateral shift y_w (mm)",
              "wheel profile y (mm)",
              {},
              {},
              false,
              "own frame: 0 at the taping line"};
  wheel.series = {
      series("left", "#1f77b4", [](const auto& r) { return r.left.main.wheel_y_m * 1e3; }),
      series(
          "right", "#d62728", [](const auto& r) { return r.right.main.wheel_y_m * 1e3; }, true)};
  Panel rail{"Contact position on the rail (Fig. 8)",
             "wheelset lateral shift y_w (mm)",
             "rail profile y (mm)",
             {},
             {},
             false,
             "own frame: 0 on the head's centre line"};
  rail.series = {
      series("left", "#1f77b4", [](const auto& r) { return r.left.main.rail_y_m * 1e3; }),
      series(
          "right", "#d62728", [](const auto& r) { return r.right.main.rail_y_m * 1e3; }, true)};
  Panel radii{"Rolling radius difference (Fig. 9)",
              "wheelset lateral shift y_w (mm)",
              "delta r = r_left - r_right (mm)",
              {},
              {},
              false,
              ""};
  radii.series = {series("delta r", "#2ca02c", [](const auto& r) { return r.delta_r_m * 1e3; })};
  Panel angles{"Contact angles (Fig. 9)",
               "wheelset lateral shift y_w (mm)",
               "contact angle (deg)",
               {},
               {},
               false,
               ""};
  constexpr double kDeg = 180.0 / 3.14159265358979;
  angles.series = {
      series("left", "#1f77b4", [](const auto& r) { return r.left.main.contact_angle_rad * kDeg; }),
      series(
          "right", "#d62728", [](const auto& r) { return r.right.main.contact_angle_rad * kDeg; },
          true)};
  Panel roll{"Wheelset roll angle (Fig. 9)",
             "wheelset lateral shift y_w (mm)",
             "roll (mrad)",
             {},
             {},
             false,
             ""};
  roll.series = {series("roll", "#9467bd", [](const auto& r) { return r.roll_rad * 1e3; })};
  Panel rolling{"Rolling radii (Fig. 9)",
                "wheelset lateral shift y_w (mm)",
                "rolling radius (mm)",
                {},
                {},
                false,
                ""};
  rolling.series = {
      series("left", "#1f77b4", [](const auto& r) { return r.left.main.rolling_radius_m * 1e3; }),
      series(
          "right", "#d62728", [](const auto& r) { return r.right.main.rolling_radius_m * 1e3; },
          true)};
  f.panels = {wheel, rail, rolling, radii, angles, roll};
  return f;
}

void RunGeometry(const GeometryOptionsCli& o) {
  const geometry::TrackSetup track = Setup(o);
  if (!(o.max_shift_m > 0 && o.max_shift_m <= 0.05)) {
    throw CommandError{kExitUsage, "--max-shift-m: must be in (0, 0.05] m"};
  }
  if (!(o.shift_step_m >= 1e-6 && o.shift_step_m <= o.max_shift_m)) {
    throw CommandError{kExitUsage, "--shift-step-m: must be in [1e-6 m, max shift]"};
  }
  if (o.max_shift_m / o.shift_step_m > 20000) {
    throw CommandError{kExitUsage, "--shift-step-m: at most 20000 shifts on each side"};
  }
  if (!(o.smooth_mm >= 0 && o.smooth_mm <= 50)) {
    throw CommandError{kExitUsage, "--smooth-mm: must be in [0, 50] mm"};
  }
  using profile::ProfileKind;
  const auto lw = LoadProfile(o.Wheel(true), ProfileKind::kWheel, "--wheel");
  const auto rw = LoadProfile(o.Wheel(false), ProfileKind::kWheel, "--wheel");
  const auto lr = LoadProfile(o.Rail(true), ProfileKind::kRail, "--rail");
  const auto rr = LoadProfile(o.Rail(false), ProfileKind::kRail, "--rail");
  geometry::GeometryOptions options;
  options.max_shift_m = o.max_shift_m;
  options.shift_step_m = o.shift_step_m;
  options.smoothing.cutoff_wavelength_m = o.smooth_mm * 1e-3;
  options.wheelset_roll = !o.no_roll;
  const geometry::WheelsetGeometry g(lw, rw, lr, rr, track, options);
  const geometry::ContactTable t = g.CalcTable();
  std::vector<double> ys, dr;
  for (const auto& r : t.rows()) {
    ys.push_back(r.y_w_m);
    dr.push_back(r.delta_r_m);
  }
  const auto amps = geometry::ConicityAmplitudes(o.max_shift_m);
  const auto con = geometry::EquivalentConicity(ys, dr, amps);
  if (!o.plot.empty()) {
    std::string error;
    if (!WriteSvg(
            GeometryFigure(t, "Wheel/rail constraint functions: " + lw.name + " on " + lr.name),
            o.plot, &error)) {
      throw CommandError{kExitUsage, error};
    }
  }
  if (o.format == "json") {
    json rows = json::array();
    for (const auto& r : t.rows()) {
      rows.push_back({{"y_w_m", r.y_w_m},
                      {"roll_rad", r.roll_rad},
                      {"vertical_m", r.vertical_m},
                      {"delta_r_m", r.delta_r_m},
                      {"left", PointJson(r.left)},
                      {"right", PointJson(r.right)}});
    }
    json conicity = json::array();
    for (size_t i = 0; i < amps.size(); ++i) {
      if (std::isfinite(con[i])) {
        conicity.push_back({{"amplitude_m", amps[i]}, {"conicity", con[i]}});
      }
    }
    auto onset = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
    json out = {{"wheel", {{"left", lw.name}, {"right", rw.name}}},
                {"rail", {{"left", lr.name}, {"right", rr.name}}},
                {"track",
                 {{"rail_cant_rad", track.rail_cant_rad},
                  {"rail_gauge_m", track.rail_gauge_m},
                  {"gauge_depth_m", track.gauge_depth_m},
                  {"flange_back_distance_m", track.flange_back_distance_m},
                  {"left_nominal_radius_m", track.left_nominal_radius_m},
                  {"right_nominal_radius_m", track.right_nominal_radius_m}}},
                {"rows", rows},
                {"flange_contact_onset_m",
                 {{"left", onset(t.flange_contact_onset_left_m())},
                  {"right", onset(t.flange_contact_onset_right_m())}}},
                {"equivalent_conicity", conicity}};
    std::cout << out.dump() << "\n";
    return;
  }
  std::printf(
      "y_w_m,roll_rad,vertical_m,delta_r_m,"
      "left_rolling_radius_m,left_contact_angle_rad,left_wheel_y_m,left_rail_y_m,"
      "left_wheel_transverse_radius_m,left_rail_transverse_radius_m,left_tape_line_distance_m,"
      "left_flange_contact,left_two_point,"
      "right_rolling_radius_m,right_contact_angle_rad,right_wheel_y_m,right_rail_y_m,"
      "right_wheel_transverse_radius_m,right_rail_transverse_radius_m,right_tape_line_distance_m,"
      "right_flange_contact,right_two_point\n");
  for (const auto& r : t.rows()) {
    std::printf("%.6g,%.8g,%.8g,%.8g", r.y_w_m, r.roll_rad, r.vertical_m, r.delta_r_m);
    for (const auto* s : {&r.left, &r.right}) {
      std::printf(",%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%d,%d", s->main.rolling_radius_m,
                  s->main.contact_angle_rad, s->main.wheel_y_m, s->main.rail_y_m,
                  s->main.wheel_transverse_radius_m, s->main.rail_transverse_radius_m,
                  s->main.tape_line_distance_m, s->main.flange_contact ? 1 : 0,
                  s->two_point ? 1 : 0);
    }
    std::printf("\n");
  }
}

void RunConicity(const std::string& file, const std::string& format, double y0_mm, double step_mm) {
  const std::string text = ReadFileOrThrow(file);
  std::vector<double> ys, dr;
  std::istringstream lines(text);
  std::string line;
  int line_no = 0;
  bool one_column = false;
  while (std::getline(lines, line)) {
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line = line.substr(0, hash);
    std::istringstream fields(line);
    std::vector<double> v;
    std::string tok;
    while (fields >> tok) {
      try {
        size_t used = 0;
        v.push_back(std::stod(tok, &used));
        if (used != tok.size() || !std::isfinite(v.back())) throw std::invalid_argument(tok);
      } catch (const std::exception&) {
        std::string message = file;
        message.append(": line ").append(std::to_string(line_no)).append(": '").append(tok);
        throw CommandError{kExitUsage, message.append("' is not a finite number")};
      }
    }
    if (v.empty()) continue;
    if (v.size() == 1) {
      one_column = true;
      ys.push_back((y0_mm + step_mm * static_cast<double>(dr.size())) * 1e-3);
      dr.push_back(v[0] * 1e-3);
    } else if (v.size() == 2 && !one_column) {
      ys.push_back(v[0] * 1e-3);
      dr.push_back(v[1] * 1e-3);
    } else {
      throw CommandError{kExitUsage, file + ": line " + std::to_string(line_no) +
                                         ": expected y (mm) and delta r (mm)"};
    }
  }
  if (ys.size() < 5) throw CommandError{kExitUsage, file + ": fewer than 5 points"};
  const double h = ys[1] - ys[0];
  for (size_t i = 1; i < ys.size(); ++i) {
    if (!(std::abs(ys[i] - ys[i - 1] - h) < 1e-6 * std::abs(h) + 1e-12) || !(h > 0)) {
      throw CommandError{kExitUsage, file + ": y must increase in equal steps (point " +
                                         std::to_string(i + 1) + ")"};
    }
  }
  const double range = std::min(-ys.front(), ys.back());
  const auto amps = geometry::ConicityAmplitudes(std::max(range, 1.5e-3) + 1e-3);
  const auto con = geometry::EquivalentConicity(ys, dr, amps);
  if (format == "json") {
    json out = json::array();
    for (size_t i = 0; i < amps.size(); ++i) {
      if (std::isfinite(con[i])) out.push_back({{"amplitude_m", amps[i]}, {"conicity", con[i]}});
    }
    std::cout << out.dump() << "\n";
    return;
  }
  std::printf("amplitude_mm,equivalent_conicity\n");
  for (size_t i = 0; i < amps.size(); ++i) {
    if (std::isfinite(con[i])) std::printf("%.2f,%.4f\n", amps[i] * 1e3, con[i]);
  }
}

}  // namespace

void RegisterGeometryCommands(CLI::App& app) {
  auto o = std::make_shared<GeometryOptionsCli>();
  auto* geo = app.add_subcommand(
      "geometry",
      "Contact geometry of a wheelset versus lateral shift: contact points, rolling radii, "
      "contact angles, roll, flange contact, equivalent conicity (EN 15302)");
  AddWheelsetOptions(geo, o.get());
  geo->add_option("--left-nominal-radius-m", o->left_radius_m, "left wheel's, when they differ");
  geo->add_option("--right-nominal-radius-m", o->right_radius_m, "right wheel's, when they differ");
  geo->add_option("--max-shift-m", o->max_shift_m, "shifts from -max to +max (m)")
      ->capture_default_str();
  geo->add_option("--shift-step-m", o->shift_step_m, "step of the shifts (m)")
      ->capture_default_str();
  geo->add_flag(
      "--no-roll", o->no_roll,
      "hold the wheelset level (roll 0), the convention of the EN 15302 benchmark's Delta "
      "r functions (docs/model.md); default: it rolls onto both rails");
  geo->add_option("--smooth-mm", o->smooth_mm, "profile smoothing cutoff wavelength (mm; 0: none)")
      ->capture_default_str();
  geo->add_option("--format", o->format, "csv (columns with units) or json")
      ->check(CLI::IsMember({"csv", "json"}))
      ->capture_default_str();
  geo->add_option("--plot", o->plot, "write an SVG of the constraint functions (Figs. 8-9)");
  geo->footer(
      "Built-in profiles: aar-1in20, heumann, s1002 (wheels); rail-132re, uic60 (rails).\n"
      "Frames: y positive to the left; a shift y_w > 0 moves the wheelset to the left, towards\n"
      "the left flange. Wheel and rail positions are in each profile's own frame.\n"
      "Example:\n  wheelwear geometry --wheel aar-1in20 --rail rail-132re --format json --plot "
      "fig8.svg");
  geo->callback([o]() { RunGeometry(*o); });

  auto file = std::make_shared<std::string>();
  auto format = std::make_shared<std::string>("csv");
  auto y0 = std::make_shared<double>(-6.8);
  auto step = std::make_shared<double>(0.1);
  auto con = app.add_subcommand(
      "conicity",
      "Equivalent conicity versus amplitude from a rolling radius difference function "
      "(EN 15302, integration of the non-linear kinematic equation)");
  con->add_option("--delta-r", *file,
                  "file: two columns, y (mm) and delta r (mm); or one column of delta r (mm) at "
                  "--y0-mm + k --step-mm")
      ->required();
  con->add_option("--format", *format, "csv or json")
      ->check(CLI::IsMember({"csv", "json"}))
      ->capture_default_str();
  con->add_option("--y0-mm", *y0, "first y of a one-column file (mm)")->capture_default_str();
  con->add_option("--step-mm", *step, "y step of a one-column file (mm)")->capture_default_str();
  con->footer("Example:\n  wheelwear conicity --delta-r delta_r.txt --format json");
  con->callback([file, format, y0, step]() { RunConicity(*file, *format, *y0, *step); });

  auto* profiles = app.add_subcommand("profiles", "Wheel and rail profiles");
  profiles->require_subcommand(1);
  auto* builtin = profiles->add_subcommand("builtin", "List the built-in profiles");
  builtin->footer("Example:\n  wheelwear profiles builtin");
  builtin->callback([]() {
    for (const auto& name : profile::BuiltinProfileNames()) {
      const auto p = profile::BuiltinProfile(name);
      std::printf("%-11s %-5s %s\n", name.c_str(), profile::KindName(p->kind), p->source.c_str());
    }
  });
  struct ShowOptions {
    std::string name, kind, format = "txt";
  };
  auto so = std::make_shared<ShowOptions>();
  auto* show = profiles->add_subcommand(
      "show", "Print a built-in profile or a profile file, in any of the formats");
  show->add_option("NAME", so->name, "built-in profile name, or a profile file of any format")
      ->required();
  show->add_option("--kind", so->kind, "wheel or rail (for a file)")
      ->check(CLI::IsMember({"wheel", "rail"}));
  show->add_option("--format", so->format, "txt (the import format), json, simpack or miniprof")
      ->check(CLI::IsMember({"txt", "json", "simpack", "miniprof"}))
      ->capture_default_str();
  show->footer(
      "Examples:\n  wheelwear profiles show s1002 --format txt > s1002.txt\n"
      "  wheelwear profiles show worn.prw --kind wheel --format miniprof > worn.whl");
  show->callback([so]() {
    std::optional<profile::Profile> p = profile::BuiltinProfile(so->name);
    if (!p) {
      if (!std::filesystem::is_regular_file(so->name)) {
        throw CommandError{kExitUsage, "no built-in profile or file named '" + so->name +
                                           "' (see wheelwear profiles builtin)"};
      }
      if (so->kind.empty()) throw CommandError{kExitUsage, "--kind: wheel or rail, for a file"};
      wheelwear::v1::Profile read;
      ThrowUnlessOk(api::ReadProfileFile(
          so->name,
          so->kind == "rail" ? wheelwear::v1::PROFILE_KIND_RAIL : wheelwear::v1::PROFILE_KIND_WHEEL,
          so->name, &read));
      p = api::ProfileFromProto(read, api::KindFromProto(read.kind()));
    }
    if (so->format == "json") {
      std::cout << json{{"name", p->name},
                        {"kind", profile::KindName(p->kind)},
                        {"source", p->source},
                        {"y_m", p->y_m},
                        {"z_m", p->z_m}}
                       .dump()
                << "\n";
    } else {
      const auto out_format = so->format == "txt" ? profile::ProfileFormat::kText
                                                  : *profile::FormatFromName(so->format);
      std::cout << profile::FormatProfile(*p, out_format);
    }
  });

  struct MeasureOptions {
    std::string name, kind = "wheel", family, rail, reference;
    bool json = false;
  };
  auto mo = std::make_shared<MeasureOptions>();
  auto* measure = profiles->add_subcommand(
      "measure", "A wheel profile's maintenance measures (EN 15313, the AAR gauge, conicity)");
  measure->add_option("PROFILE", mo->name, "built-in wheel profile name, or a profile file")
      ->required();
  measure
      ->add_option("--family", mo->family,
                   "en or aar: whose limits and gauge the measures are read for (default: aar "
                   "for aar-1in20 and heumann, else en)")
      ->check(CLI::IsMember({"en", "aar"}));
  measure->add_option("--new", mo->reference,
                      "the new profile the hollow is measured against (default: the profile "
                      "itself, right for straight coned treads)");
  measure->add_option("--rail", mo->rail,
                      "a rail profile: adds the equivalent conicity at 3 mm (EN 15302) on a "
                      "standard track with that rail");
  measure->add_flag("--json", mo->json, "one JSON object");
  measure->footer(
      "Prints sh_m, sd_m, qr_m (EN 15313: flange height, thickness 10 mm out, slope),\n"
      "aar_flange_height_m and aar_flange_thickness_m (the AAR gauge, 3/8 in out), hollow_m,\n"
      "vertical_flange_m (how high the flank is worn vertical) and, with --rail,\n"
      "equivalent_conicity_3mm (docs/model.md, \"Wheel measures\").\n"
      "Example:\n  wheelwear profiles measure s1002 --rail uic60 --json");
  measure->callback([mo]() {
    const profile::Profile wheel = LoadProfile(mo->name, profile::ProfileKind::kWheel, "PROFILE");
    const std::optional<profile::Profile> reference =
        mo->reference.empty()
            ? std::nullopt
            : std::optional(LoadProfile(mo->reference, profile::ProfileKind::kWheel, "--new"));
    const profile::Profile* ref = reference ? &*reference : nullptr;
    profile::WheelMeasures en, aar;
    for (auto [m, is_aar] : {std::pair{&en, false}, std::pair{&aar, true}}) {
      if (auto e = profile::MeasureWheel(wheel, profile::GaugeSettings(wheel, is_aar), m, ref)) {
        throw CommandError{kExitUsage, mo->name + ": cannot be measured: " + *e};
      }
    }
    const bool family_aar = mo->family.empty() ? profile::IsAarWheel(wheel) : mo->family == "aar";
    json out = {{"profile", wheel.name},
                {"family", family_aar ? "aar" : "en"},
                {"sh_m", en.flange_height_m},
                {"sd_m", en.flange_thickness_m},
                {"qr_m", en.flange_slope_m},
                {"aar_flange_height_m", aar.flange_height_m},
                {"aar_flange_thickness_m", aar.flange_thickness_m},
                {"hollow_m", (family_aar ? aar : en).hollow_m},
                {"vertical_flange_m", aar.vertical_flange_m}};
    if (!mo->rail.empty()) {
      const profile::Profile rail = LoadProfile(mo->rail, profile::ProfileKind::kRail, "--rail");
      // The family's track: EN 15302's set-up for EN wheels, the thesis' US one for AAR wheels.
      GeometryOptionsCli setup;
      setup.setup = family_aar ? "thesis" : "en";
      const geometry::WheelsetGeometry g(wheel, wheel, rail, rail, Setup(setup), {});
      std::vector<double> ys, dr;
      const geometry::ContactTable table = g.CalcTable();
      for (const auto& r : table.rows()) {
        ys.push_back(r.y_w_m);
        dr.push_back(r.delta_r_m);
      }
      const double c = geometry::EquivalentConicity(ys, dr, {3e-3}).at(0);
      out["equivalent_conicity_3mm"] = std::isfinite(c) ? json(c) : json(nullptr);
    }
    if (mo->json) {
      std::cout << out.dump() << "\n";
      return;
    }
    for (const auto& [key, value] : out.items()) {
      std::cout << key << " " << (value.is_string() ? value.get<std::string>() : value.dump())
                << "\n";
    }
  });
}

}  // namespace wheelwear::client
