#include "client/cli.h"

#include <algorithm>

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

api::ProfileLookup LocalProfiles(const std::filesystem::path& case_dir) {
  return api::BuiltinsThen(LocalProfileFiles(case_dir));
}

const std::string& WheelsetOptions::Wheel(bool left) const {
  const std::string& own = left ? left_wheel : right_wheel;
  return own.empty() ? wheel : own;
}

const std::string& WheelsetOptions::Rail(bool left) const {
  const std::string& own = left ? left_rail : right_rail;
  return own.empty() ? rail : own;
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
