#include "client/cli.h"

#include <algorithm>
#include <tuple>
#include <utility>

#include "api/profiles.h"
#include "base/read_file.h"

namespace wheelwear::client {

void ThrowUnlessOk(const wheelwear::Status& status) {
  using Code = wheelwear::Status::Code;
  switch (status.code()) {
    case Code::kOk:
      return;
    case Code::kInvalidArgument:
    case Code::kFailedPrecondition:
    case Code::kNotFound:
    case Code::kAlreadyExists:
      throw CommandError{kExitUsage, status.message()};
    default:
      throw CommandError{kExitInternal, status.message()};
  }
}

std::string ReadFileOrThrow(const std::string& path) {
  std::string text;
  if (!base::ReadFile(path, &text)) throw CommandError{kExitUsage, "cannot read " + path};
  return text;
}

void InlineCaseFiles(const std::string& case_file, const std::filesystem::path& case_dir,
                     wheelwear::v1::JobSpec* spec) {
  if (auto e = api::InlineCaseFiles(case_dir.string(), spec)) {
    throw CommandError{kExitUsage, case_file + ": " + *e};
  }
}

api::ProfileFinder LocalProfileFiles(const std::filesystem::path& case_dir) {
  return [case_dir](const std::string& name,
                    wheelwear::v1::ProfileKind kind) -> std::optional<wheelwear::v1::Profile> {
    std::filesystem::path file(name);
    if (file.is_relative()) file = case_dir / file;
    if (!std::filesystem::is_regular_file(file)) return std::nullopt;
    wheelwear::v1::Profile read;
    ThrowUnlessOk(api::ReadProfileFile(file.string(), kind, name, &read));
    return read;
  };
}

const std::string& WheelsetOptions::Wheel(bool left) const {
  const std::string& own = left ? left_wheel : right_wheel;
  return own.empty() ? wheel : own;
}

const std::string& WheelsetOptions::Rail(bool left) const {
  const std::string& own = left ? left_rail : right_rail;
  return own.empty() ? rail : own;
}

wheelwear::v1::TrackGeometry WheelsetOptions::Track() const {
  wheelwear::v1::TrackGeometry t;
  if (setup == "en") t = api::EuropeanTrackGeometry();
  if (cant_rad) t.set_rail_cant_rad(*cant_rad);
  if (gauge_m) t.set_rail_gauge_m(*gauge_m);
  if (gauge_depth_m) t.set_gauge_depth_m(*gauge_depth_m);
  if (flange_back_m) t.set_wheelset_gauge_m(*flange_back_m);
  if (radius_m) t.set_nominal_rolling_radius_m(*radius_m);
  return t;
}

void WheelsetOptions::SetProfiles(bool local, wheelwear::v1::ProfileRef* left_wheel_ref,
                                  wheelwear::v1::ProfileRef* right_wheel_ref,
                                  wheelwear::v1::ProfileRef* left_rail_ref,
                                  wheelwear::v1::ProfileRef* right_rail_ref) const {
  using wheelwear::v1::PROFILE_KIND_RAIL;
  using wheelwear::v1::PROFILE_KIND_WHEEL;
  const std::tuple<const std::string&, wheelwear::v1::ProfileKind, wheelwear::v1::ProfileRef*,
                   const char*>
      sides[] = {{Wheel(true), PROFILE_KIND_WHEEL, left_wheel_ref, "left_wheel"},
                 {Wheel(false), PROFILE_KIND_WHEEL, right_wheel_ref, "right_wheel"},
                 {Rail(true), PROFILE_KIND_RAIL, left_rail_ref, "left_rail"},
                 {Rail(false), PROFILE_KIND_RAIL, right_rail_ref, "right_rail"}};
  for (const auto& [arg, kind, ref, field] : sides) {
    try {
      ThrowUnlessOk(api::ProfileRefOf(arg, kind, ref));
    } catch (CommandError& e) {
      e.message = std::string(field) + ": " + e.message;
      throw;
    }
    if (local && ref->has_name() && !api::IsBuiltinProfile(arg)) {
      throw CommandError{kExitUsage, std::string(field) + ": no built-in profile or file named '" +
                                         arg + "' (see wheelwear profiles builtin)"};
    }
  }
}

void WheelsetOptions::RunInOptionWords(const std::function<void()>& command) const {
  try {
    command();
  } catch (CommandError& e) {
    e.message = InOptionWords(e.message);
    throw;
  }
}

std::string WheelsetOptions::InOptionWords(const std::string& message) const {
  const std::pair<const char*, std::string> options[] = {
      {"left_wheel", left_wheel.empty() ? "--wheel" : "--left-wheel"},
      {"right_wheel", right_wheel.empty() ? "--wheel" : "--right-wheel"},
      {"left_rail", left_rail.empty() ? "--rail" : "--left-rail"},
      {"right_rail", right_rail.empty() ? "--rail" : "--right-rail"},
      {"track.rail_cant_rad", "--cant-rad"},
      {"track.rail_gauge_m", "--rail-gauge-m"},
      {"track.gauge_depth_m", "--gauge-depth-m"},
      {"track.wheelset_gauge_m", "--flange-back-distance-m"},
      {"track.nominal_rolling_radius_m", "--nominal-radius-m"}};
  const size_t colon = message.find(": ");
  if (colon == std::string::npos) return message;
  std::string field = message.substr(0, colon);
  if (field.ends_with(".name")) field.resize(field.size() - 5);
  for (const auto& [from, to] : options) {
    if (field == from) return to + message.substr(colon);
  }
  return message;
}

void AddWheelsetOptions(CLI::App* command, WheelsetOptions* o) {
  command->add_option("--wheel", o->wheel, "wheel profile, built-in name or file (both sides)")
      ->capture_default_str();
  command->add_option("--rail", o->rail, "rail profile, built-in name or file (both sides)")
      ->capture_default_str();
  command->add_option("--left-wheel", o->left_wheel, "left wheel, when the sides differ");
  command->add_option("--right-wheel", o->right_wheel, "right wheel, when the sides differ");
  command->add_option("--left-rail", o->left_rail, "left rail, when the sides differ");
  command->add_option("--right-rail", o->right_rail, "right rail, when the sides differ");
  command
      ->add_option("--setup", o->setup,
                   "track set-up: thesis (56.5 in gauge at 5/8 in, 53.0 in back-to-back, 16.5 in "
                   "wheels) or en (1435 mm at 14 mm, 1360 mm, 460 mm)")
      ->check(CLI::IsMember({"thesis", "en"}))
      ->capture_default_str();
  command->add_option("--cant-rad", o->cant_rad, "rail cant, inward (default 1:40 = 0.025 rad)");
  command->add_option("--rail-gauge-m", o->gauge_m, "rail gauge (m)");
  command->add_option("--gauge-depth-m", o->gauge_depth_m,
                      "depth below the top of rail where the gauge is measured (m)");
  command->add_option("--flange-back-distance-m", o->flange_back_m, "wheel back-to-back (m)");
  command->add_option("--nominal-radius-m", o->radius_m, "wheel radius at the taping line (m)");
}

std::string ProgressBar(double fraction, int width) {
  const double f = std::clamp(fraction, 0.0, 1.0);
  const int filled = static_cast<int>(f * width + 1e-9);
  return "[" + std::string(static_cast<size_t>(filled), '#') +
         std::string(static_cast<size_t>(width - filled), ' ') + "]";
}

}  // namespace wheelwear::client
