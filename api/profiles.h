// Profiles as the API's messages, for the commands that name them: profile files of any format,
// and the references a request carries.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "base/status.h"
#include "wheelwear/v1/job.pb.h"
#include "wheelwear/v1/profile.pb.h"

namespace wheelwear::api {

// A profile file in any of the formats of sim/profile/formats.h (found from its content), of
// `kind` and named `name`. INVALID_ARGUMENT "cannot read PATH" or "PATH: line N: reason".
Status ReadProfileFile(const std::string& path, wheelwear::v1::ProfileKind kind,
                       const std::string& name, wheelwear::v1::Profile* out);

// A profile as a command names it, the way a request carries it: a built-in by its name; an
// existing file read and sent inline (a daemon cannot read the client's files); any other name
// as a name (a profile stored in the daemon). A file that does not parse is INVALID_ARGUMENT.
Status ProfileRefOf(const std::string& name_or_file, wheelwear::v1::ProfileKind kind,
                    wheelwear::v1::ProfileRef* out);

// The built-in profiles (`wheelwear profiles builtin`), and one by its name (false: none).
std::vector<wheelwear::v1::Profile> BuiltinProfileList();
bool BuiltinProfile(const std::string& name, wheelwear::v1::Profile* out);

// "wheel" or "rail".
const char* KindName(wheelwear::v1::ProfileKind kind);

// A profile written in a format by its name: "txt" (the plain text format), "simpack" or
// "miniprof" (sim/profile/formats.h); INVALID_ARGUMENT for another name.
Status FormatProfile(const wheelwear::v1::Profile& p, const std::string& format, std::string* out);

// A wheel profile's maintenance measures (`wheelwear profiles measure`, docs/model.md "Wheel
// measures"): read as EN 15313 and as the AAR gauge do, the hollow against `reference` (null:
// the profile itself) and, with a rail, the equivalent conicity at 3 mm (EN 15302) on the
// family's standard track (EN 15302's for EN wheels, the thesis' US one for AAR wheels).
struct WheelProfileMeasures {
  bool aar_family = false;  // as asked, else the AAR's for AAR wheels (aar-1in20, heumann)
  wheelwear::v1::WheelMeasures en, aar;
  std::optional<double> conicity_3mm;  // with a rail, where defined
};
// `aar_family` unset: from the profile. INVALID_ARGUMENT with the reason when a profile cannot
// be measured.
Status MeasureWheelProfile(const wheelwear::v1::Profile& wheel,
                           const wheelwear::v1::Profile* reference,
                           const wheelwear::v1::Profile* rail, std::optional<bool> aar_family,
                           WheelProfileMeasures* out);

// A profile in the plain text format (sim/profile/profile.h): its name, kind and source in the
// comments, then its points in mm.
std::string ProfileText(const wheelwear::v1::Profile& p);

}  // namespace wheelwear::api
