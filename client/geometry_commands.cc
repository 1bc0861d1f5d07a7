// Local geometry tools: wheelwear geometry, wheelwear conicity, wheelwear profiles builtin|show.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "api/contact.h"
#include "api/profiles.h"
#include "client/call.h"
#include "client/cli.h"
#include "client/svg_plot.h"

namespace wheelwear::client {
namespace {

namespace v1 = wheelwear::v1;
using nlohmann::json;

// A built-in name or a profile file of any format, of `kind`; errors name the option `what`.
v1::Profile LoadProfile(const std::string& name_or_file, v1::ProfileKind kind,
                        const std::string& what) {
  v1::Profile p;
  if (api::BuiltinProfile(name_or_file, &p)) {
    if (p.kind() != kind) {
      throw CommandError{kExitUsage, what + ": " + name_or_file + " is a " +
                                         api::KindName(p.kind()) + " profile, not a " +
                                         api::KindName(kind)};
    }
    return p;
  }
  const Status s = api::ReadProfileFile(name_or_file, kind, name_or_file, &p);
  if (!s.ok()) throw CommandError{kExitUsage, what + ": " + s.message()};
  return p;
}

struct GeometryOptionsCli : WheelsetOptions {
  std::optional<double> left_radius_m, right_radius_m;
  double max_shift_m = 0.015;
  double shift_step_m = 1e-4;
  double smooth_mm = 4.0;
  bool no_roll = false;
  std::string format = "csv";
  std::string plot;
};

json PointJson(const v1::ContactPoint& s) {
  auto radius = [](double r) { return std::isfinite(r) ? json(r) : json(nullptr); };
  json j = {{"rolling_radius_m", s.rolling_radius_m()},
            {"contact_angle_rad", s.contact_angle_rad()},
            {"wheel_y_m", s.wheel_y_m()},
            {"rail_y_m", s.rail_y_m()},
            {"wheel_transverse_radius_m", radius(s.wheel_transverse_radius_m())},
            {"rail_transverse_radius_m", radius(s.rail_transverse_radius_m())},
            {"tape_line_distance_m", s.tape_line_distance_m()},
            {"flange_contact", s.flange_contact()},
            {"two_point", s.two_point()}};
  if (s.two_point()) {
    j["second"] = {{"rolling_radius_m", s.second().rolling_radius_m()},
                   {"contact_angle_rad", s.second().contact_angle_rad()},
                   {"wheel_y_m", s.second().wheel_y_m()},
                   {"rail_y_m", s.second().rail_y_m()},
                   {"gap_m", s.second().gap_m()}};
  }
  return j;
}

Figure GeometryFigure(const v1::ComputeContactGeometryResponse& t, const std::string& title) {
  Figure f;
  f.title = title;
  f.columns = 2;
  auto series = [&](const char* name, const char* color, auto value, bool dashed = false) {
    Series s{name, color, {}, {}, dashed};
    for (const auto& r : t.rows()) {
      s.x.push_back(r.y_w_m() * 1e3);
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
      series("left", "#1f77b4", [](const auto& r) { return r.left().wheel_y_m() * 1e3; }),
      series(
          "right", "#d62728", [](const auto& r) { return r.right().wheel_y_m() * 1e3; }, true)};
  Panel rail{"Contact position on the rail (Fig. 8)",
             "wheelset lateral shift y_w (mm)",
             "rail profile y (mm)",
             {},
             {},
             false,
             "own frame: 0 on the head's centre line"};
  rail.series = {
      series("left", "#1f77b4", [](const auto& r) { return r.left().rail_y_m() * 1e3; }),
      series(
          "right", "#d62728", [](const auto& r) { return r.right().rail_y_m() * 1e3; }, true)};
  Panel radii{"Rolling radius difference (Fig. 9)",
              "wheelset lateral shift y_w (mm)",
              "delta r = r_left - r_right (mm)",
              {},
              {},
              false,
              ""};
  radii.series = {series("delta r", "#2ca02c", [](const auto& r) { return r.delta_r_m() * 1e3; })};
  Panel angles{"Contact angles (Fig. 9)",
               "wheelset lateral shift y_w (mm)",
               "contact angle (deg)",
               {},
               {},
               false,
               ""};
  constexpr double kDeg = 180.0 / 3.14159265358979;
  angles.series = {
      series("left", "#1f77b4", [](const auto& r) { return r.left().contact_angle_rad() * kDeg; }),
      series(
          "right", "#d62728", [](const auto& r) { return r.right().contact_angle_rad() * kDeg; },
          true)};
  Panel roll{"Wheelset roll angle (Fig. 9)",
             "wheelset lateral shift y_w (mm)",
             "roll (mrad)",
             {},
             {},
             false,
             ""};
  roll.series = {series("roll", "#9467bd", [](const auto& r) { return r.roll_rad() * 1e3; })};
  Panel rolling{"Rolling radii (Fig. 9)",
                "wheelset lateral shift y_w (mm)",
                "rolling radius (mm)",
                {},
                {},
                false,
                ""};
  rolling.series = {
      series("left", "#1f77b4", [](const auto& r) { return r.left().rolling_radius_m() * 1e3; }),
      series(
          "right", "#d62728", [](const auto& r) { return r.right().rolling_radius_m() * 1e3; },
          true)};
  f.panels = {wheel, rail, rolling, radii, angles, roll};
  return f;
}

v1::ComputeContactGeometryRequest GeometryRequest(const GeometryOptionsCli& o, bool local) {
  // Zero is the API's "unset" here, and the smoothing is in mm: refused as the option says.
  if (!(o.max_shift_m > 0 && o.max_shift_m <= 0.05)) {
    throw CommandError{kExitUsage, "--max-shift-m: must be in (0, 0.05] m"};
  }
  if (!(o.shift_step_m >= 1e-6 && o.shift_step_m <= o.max_shift_m)) {
    throw CommandError{kExitUsage, "--shift-step-m: must be in [1e-6 m, max shift]"};
  }
  if (!(o.smooth_mm >= 0 && o.smooth_mm <= 50)) {
    throw CommandError{kExitUsage, "--smooth-mm: must be in [0, 50] mm"};
  }
  v1::ComputeContactGeometryRequest r;
  o.SetProfiles(local, r.mutable_left_wheel(), r.mutable_right_wheel(), r.mutable_left_rail(),
                r.mutable_right_rail());
  *r.mutable_track() = o.Track();
  r.set_max_shift_m(o.max_shift_m);
  r.set_shift_step_m(o.shift_step_m);
  r.set_hold_level(o.no_roll);
  r.set_smoothing_wavelength_m(o.smooth_mm * 1e-3);
  if (o.left_radius_m) r.set_left_nominal_radius_m(*o.left_radius_m);
  if (o.right_radius_m) r.set_right_nominal_radius_m(*o.right_radius_m);
  return r;
}

void RunGeometry(const GlobalOptions& global, const GeometryOptionsCli& o) {
  const v1::ComputeContactGeometryRequest request = GeometryRequest(o, !DaemonNamed(global.server));
  const auto t = CallOrLocal(
      global, &v1::Wheelwear::Stub::ComputeContactGeometry, request,
      [](const v1::ComputeContactGeometryRequest& q, v1::ComputeContactGeometryResponse* a) {
        return api::ComputeContactGeometry(q, api::BuiltinProfiles(), a);
      });
  const std::string& lw = o.Wheel(true);
  const std::string& lr = o.Rail(true);
  if (!o.plot.empty()) {
    std::string error;
    if (!WriteSvg(GeometryFigure(t, "Wheel/rail constraint functions: " + lw + " on " + lr), o.plot,
                  &error)) {
      throw CommandError{kExitUsage, error};
    }
  }
  if (o.format == "json") {
    json rows = json::array();
    for (const auto& r : t.rows()) {
      rows.push_back({{"y_w_m", r.y_w_m()},
                      {"roll_rad", r.roll_rad()},
                      {"vertical_m", r.vertical_m()},
                      {"delta_r_m", r.delta_r_m()},
                      {"left", PointJson(r.left())},
                      {"right", PointJson(r.right())}});
    }
    json conicity = json::array();
    for (const auto& c : t.equivalent_conicity()) {
      conicity.push_back({{"amplitude_m", c.amplitude_m()}, {"conicity", c.conicity()}});
    }
    auto onset = [](double v) { return std::isnan(v) ? json(nullptr) : json(v); };
    const v1::TrackGeometry& track = t.track();
    auto radius = [&](double own) { return own != 0 ? own : track.nominal_rolling_radius_m(); };
    json out = {{"wheel", {{"left", lw}, {"right", o.Wheel(false)}}},
                {"rail", {{"left", lr}, {"right", o.Rail(false)}}},
                {"track",
                 {{"rail_cant_rad", track.rail_cant_rad()},
                  {"rail_gauge_m", track.rail_gauge_m()},
                  {"gauge_depth_m", track.gauge_depth_m()},
                  {"flange_back_distance_m", track.wheelset_gauge_m()},
                  {"left_nominal_radius_m", radius(request.left_nominal_radius_m())},
                  {"right_nominal_radius_m", radius(request.right_nominal_radius_m())}}},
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
    std::printf("%.6g,%.8g,%.8g,%.8g", r.y_w_m(), r.roll_rad(), r.vertical_m(), r.delta_r_m());
    for (const auto* s : {&r.left(), &r.right()}) {
      std::printf(",%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%d,%d", s->rolling_radius_m(),
                  s->contact_angle_rad(), s->wheel_y_m(), s->rail_y_m(),
                  s->wheel_transverse_radius_m(), s->rail_transverse_radius_m(),
                  s->tape_line_distance_m(), s->flange_contact() ? 1 : 0, s->two_point() ? 1 : 0);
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
  const std::vector<v1::ConicityPoint> con =
      api::EquivalentConicity(ys, dr, std::max(range, 1.5e-3) + 1e-3);
  if (format == "json") {
    json out = json::array();
    for (const auto& c : con) {
      out.push_back({{"amplitude_m", c.amplitude_m()}, {"conicity", c.conicity()}});
    }
    std::cout << out.dump() << "\n";
    return;
  }
  std::printf("amplitude_mm,equivalent_conicity\n");
  for (const auto& c : con) std::printf("%.2f,%.4f\n", c.amplitude_m() * 1e3, c.conicity());
}

}  // namespace

void RegisterGeometryCommands(CLI::App& app, const GlobalOptions& global) {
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
  geo->callback([&global, o]() { o->RunInOptionWords([&] { RunGeometry(global, *o); }); });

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
    for (const v1::Profile& p : api::BuiltinProfileList()) {
      std::printf("%-11s %-5s %s\n", p.name().c_str(), api::KindName(p.kind()), p.source().c_str());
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
    v1::Profile p;
    if (!api::BuiltinProfile(so->name, &p)) {
      if (!std::filesystem::is_regular_file(so->name)) {
        throw CommandError{kExitUsage, "no built-in profile or file named '" + so->name +
                                           "' (see wheelwear profiles builtin)"};
      }
      if (so->kind.empty()) throw CommandError{kExitUsage, "--kind: wheel or rail, for a file"};
      ThrowUnlessOk(api::ReadProfileFile(
          so->name, so->kind == "rail" ? v1::PROFILE_KIND_RAIL : v1::PROFILE_KIND_WHEEL, so->name,
          &p));
    }
    if (so->format == "json") {
      std::cout << json{{"name", p.name()},
                        {"kind", api::KindName(p.kind())},
                        {"source", p.source()},
                        {"y_m", std::vector<double>(p.y_m().begin(), p.y_m().end())},
                        {"z_m", std::vector<double>(p.z_m().begin(), p.z_m().end())}}
                       .dump()
                << "\n";
    } else {
      std::string text;
      ThrowUnlessOk(api::FormatProfile(p, so->format, &text));
      std::cout << text;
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
    const v1::Profile wheel = LoadProfile(mo->name, v1::PROFILE_KIND_WHEEL, "PROFILE");
    const std::optional<v1::Profile> reference =
        mo->reference.empty()
            ? std::nullopt
            : std::optional(LoadProfile(mo->reference, v1::PROFILE_KIND_WHEEL, "--new"));
    const std::optional<v1::Profile> rail =
        mo->rail.empty() ? std::nullopt
                         : std::optional(LoadProfile(mo->rail, v1::PROFILE_KIND_RAIL, "--rail"));
    api::WheelProfileMeasures m;
    const Status s = api::MeasureWheelProfile(
        wheel, reference ? &*reference : nullptr, rail ? &*rail : nullptr,
        mo->family.empty() ? std::nullopt : std::optional(mo->family == "aar"), &m);
    if (!s.ok()) throw CommandError{kExitUsage, mo->name + ": cannot be measured: " + s.message()};
    const v1::WheelMeasures& own = m.aar_family ? m.aar : m.en;
    json out = {{"profile", wheel.name()},
                {"family", m.aar_family ? "aar" : "en"},
                {"sh_m", m.en.flange_height_m()},
                {"sd_m", m.en.flange_thickness_m()},
                {"qr_m", m.en.flange_slope_m()},
                {"aar_flange_height_m", m.aar.flange_height_m()},
                {"aar_flange_thickness_m", m.aar.flange_thickness_m()},
                {"hollow_m", own.hollow_m()},
                {"vertical_flange_m", m.aar.vertical_flange_m()}};
    if (rail) {
      out["equivalent_conicity_3mm"] = m.conicity_3mm ? json(*m.conicity_3mm) : json(nullptr);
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
