#include "api/profiles.h"

#include <cmath>
#include <filesystem>
#include <utility>

#include "api/jobspec.h"
#include "base/read_file.h"
#include "sim/geometry/wheelset_geometry.h"
#include "sim/profile/builtin.h"
#include "sim/profile/formats.h"
#include "sim/profile/measures.h"

namespace wheelwear::api {

Status ReadProfileFile(const std::string& path, wheelwear::v1::ProfileKind kind,
                       const std::string& name, wheelwear::v1::Profile* out) {
  std::string text;
  if (!base::ReadFile(path, &text)) return Status::InvalidArgument("cannot read " + path);
  auto r = profile::ParseProfile(text, KindFromProto(kind), name, "file: " + path);
  if (!r.profile) return Status::InvalidArgument(path + ": " + r.error);
  *out = ProfileToProto(*r.profile);
  return Status::Ok();
}

Status ProfileRefOf(const std::string& name_or_file, wheelwear::v1::ProfileKind kind,
                    wheelwear::v1::ProfileRef* out) {
  out->Clear();
  if (!profile::BuiltinProfile(name_or_file) && std::filesystem::is_regular_file(name_or_file)) {
    return ReadProfileFile(name_or_file, kind, name_or_file, out->mutable_inline_());
  }
  out->set_name(name_or_file);
  return Status::Ok();
}

std::vector<wheelwear::v1::Profile> BuiltinProfileList() {
  std::vector<wheelwear::v1::Profile> out;
  for (const std::string& name : profile::BuiltinProfileNames()) {
    out.push_back(ProfileToProto(*profile::BuiltinProfile(name)));
  }
  return out;
}

bool BuiltinProfile(const std::string& name, wheelwear::v1::Profile* out) {
  const std::optional<profile::Profile> p = profile::BuiltinProfile(name);
  if (p) *out = ProfileToProto(*p);
  return p.has_value();
}

const char* KindName(wheelwear::v1::ProfileKind kind) {
  return profile::KindName(KindFromProto(kind));
}

Status FormatProfile(const wheelwear::v1::Profile& p, const std::string& format, std::string* out) {
  const std::optional<profile::ProfileFormat> f =
      format == "txt" ? profile::ProfileFormat::kText : profile::FormatFromName(format);
  if (!f) return Status::InvalidArgument("format: txt, simpack or miniprof (got " + format + ")");
  *out = profile::FormatProfile(ProfileFromProto(p, KindFromProto(p.kind())), *f);
  return Status::Ok();
}

Status MeasureWheelProfile(const wheelwear::v1::Profile& wheel_message,
                           const wheelwear::v1::Profile* reference_message,
                           const wheelwear::v1::Profile* rail_message,
                           std::optional<bool> aar_family, WheelProfileMeasures* out) {
  const profile::Profile wheel = ProfileFromProto(wheel_message, profile::ProfileKind::kWheel);
  std::optional<profile::Profile> reference;
  if (reference_message != nullptr) {
    reference = ProfileFromProto(*reference_message, profile::ProfileKind::kWheel);
  }
  *out = {};
  for (auto [to, is_aar] : {std::pair{&out->en, false}, std::pair{&out->aar, true}}) {
    profile::WheelMeasures m;
    if (auto e = profile::MeasureWheel(wheel, profile::GaugeSettings(wheel, is_aar), &m,
                                       reference ? &*reference : nullptr)) {
      return Status::InvalidArgument(*e);
    }
    MeasuresToProto(m, to);
  }
  out->aar_family = aar_family.value_or(profile::IsAarWheel(wheel));
  if (rail_message == nullptr) return Status::Ok();
  const profile::Profile rail = ProfileFromProto(*rail_message, profile::ProfileKind::kRail);
  const geometry::WheelsetGeometry g(
      wheel, wheel, rail, rail,
      out->aar_family ? geometry::TrackSetup{} : geometry::EuropeanTrackSetup(), {});
  std::vector<double> ys, dr;
  const geometry::ContactTable table = g.CalcTable();
  for (const auto& r : table.rows()) {
    ys.push_back(r.y_w_m);
    dr.push_back(r.delta_r_m);
  }
  const double c = geometry::EquivalentConicity(ys, dr, {3e-3}).at(0);
  if (std::isfinite(c)) out->conicity_3mm = c;
  return Status::Ok();
}

std::string ProfileText(const wheelwear::v1::Profile& p) {
  return profile::FormatProfileText(ProfileFromProto(p, KindFromProto(p.kind())));
}

}  // namespace wheelwear::api
