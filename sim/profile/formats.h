// Profiles in the formats engineers exchange, read and written; the format is found from the
// file's content, not its name (docs/model.md, "Profile files").
//
// - text: the plain "y z" format of profile.h (mm, our frame).
// - SIMPACK .prw (wheel) / .prr (rail): sections header, spline and point; header.type 1 is a
//   wheel, 0 a rail. The spline section's processing fields are applied in SIMPACK's order:
//   point.dist.min, shift.y/shift.z, rotate (about the origin, in units.ang.f per rad),
//   bound.y (points outside dropped) and bound.z (clipped) when min < max, mirror.y, mirror.z,
//   inversion, units.len.f (length units per metre). SIMPACK's z points down: z = -z_simpack.
// - MiniProf .whl (wheel) / .ban (rail): "Key=Value" header lines, a blank line, then rows of
//   numbers whose columns ColumnDef names (X lateral, Y vertical; default "X,Y"), in mm, X
//   increasing towards the track centre and Y up: y = -X, z = Y.
// The origin stays where the file puts it.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "sim/profile/profile.h"

namespace wheelwear::profile {

enum class ProfileFormat { kText, kSimpack, kMiniProf };

const char* FormatName(ProfileFormat format);  // "text", "simpack", "miniprof"
std::optional<ProfileFormat> FormatFromName(std::string_view name);

// The format of a file's text: SIMPACK when a line opens its header or spline section, MiniProf
// when the first line is a "Key=Value" pair, plain text otherwise.
ProfileFormat DetectProfileFormat(std::string_view text);

// Reads a profile in any of the formats, found from the content. A SIMPACK header.type that says
// the other kind is an error. Nothing half-read is returned; errors are "line N: reason".
ParseResult ParseProfile(std::string_view text, ProfileKind kind, std::string name,
                         std::string source);
ParseResult ParseSimpackProfile(std::string_view text, ProfileKind kind, std::string name,
                                std::string source);
ParseResult ParseMiniProfProfile(std::string_view text, ProfileKind kind, std::string name,
                                 std::string source);

// Writes a profile in a format; reading it back gives the same points within 1e-9 m.
std::string FormatProfile(const Profile& profile, ProfileFormat format);

}  // namespace wheelwear::profile
