#include "api/profiles.h"

#include <filesystem>
#include <utility>

#include "api/jobspec.h"
#include "base/read_file.h"
#include "sim/profile/builtin.h"
#include "sim/profile/formats.h"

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

std::string ProfileText(const wheelwear::v1::Profile& p) {
  return profile::FormatProfileText(ProfileFromProto(p, KindFromProto(p.kind())));
}

}  // namespace wheelwear::api
