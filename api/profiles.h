// Profiles as the API's messages, for the commands that name them: profile files of any format,
// and the references a request carries.
#pragma once

#include <string>

#include "base/status.h"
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

// A profile in the plain text format (sim/profile/profile.h): its name, kind and source in the
// comments, then its points in mm.
std::string ProfileText(const wheelwear::v1::Profile& p);

}  // namespace wheelwear::api
