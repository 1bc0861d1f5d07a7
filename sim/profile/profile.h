// Wheel and rail profiles: the points, their validation, and the plain text format.
//
// Convention (docs/model.md, "Profiles"): a profile lives in its own frame, lateral y positive
// towards the field side (away from the track centre), vertical z positive upwards. A wheel's
// origin is the tread datum on the taping line, so its flange tip has negative z; a rail's origin
// is the top of the head on its centre line. Points are ordered by strictly increasing y: a
// profile is the graph z(y), which also guarantees a simple (non-self-intersecting) curve.
//
// Text format: one point per line, "y z" in millimetres separated by blanks or a comma; '#'
// starts a comment; blank lines are ignored. Points may be given in decreasing y; they are
// stored increasing.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace wheelwear::profile {

enum class ProfileKind { kWheel, kRail };

const char* KindName(ProfileKind kind);  // "wheel" or "rail"

struct Profile {
  std::string name;
  ProfileKind kind = ProfileKind::kWheel;
  std::vector<double> y_m;  // strictly increasing
  std::vector<double> z_m;
  std::string source;  // where it comes from: "builtin: ...", a file name, ...
};

inline constexpr size_t kMinPoints = 20;
inline constexpr size_t kMaxPoints = 20000;

// z at y, linearly between the points (the end values outside them); and of points given apart.
double HeightAtM(const Profile& profile, double y_m);
double HeightAtM(std::span<const double> ys_m, std::span<const double> zs_m, double y_m);

// Checks what a usable profile needs. Empty when valid; otherwise one line with the reason.
// (Line numbers are the parser's; here points count from 1.)
std::optional<std::string> ValidateProfile(const Profile& profile);

struct ParseResult {
  std::optional<Profile> profile;  // set only when the whole text is valid
  std::string error;               // "line N: reason" or "reason"
};

// Parses the text format. Nothing half-read is ever returned.
ParseResult ParseProfileText(std::string_view text, ProfileKind kind, std::string name,
                             std::string source);

// For the readers of every format (formats.h). ParseNumber reads one number ('+' allowed, finite)
// or says why it is not one. CheckParsedPoints orders the points read by increasing y, checks
// them (ValidateProfile, a monotonic y, no self-crossing) and names the source line of a bad
// point: lines[i] is the line point i was read from.
std::optional<std::string> ParseNumber(std::string_view token, double* out);
ParseResult CheckParsedPoints(Profile p, std::vector<int> lines);

// The text format, with a header of comments naming the profile and the convention.
std::string FormatProfileText(const Profile& profile);

// The mirror image about z (y -> -y), for the other side of the track.
Profile Mirrored(const Profile& profile);

// The signed curvature at each point of `profile` (1/m, > 0 where the curve bends upwards): that
// of the circle through the point and the two an arc length `base_m` before and after it along
// the polyline. Unlike z''(y) it stays well conditioned on near-vertical flanks and faces; 0
// within `base_m` of either end.
std::vector<double> CircleCurvatures(const Profile& profile, double base_m);

}  // namespace wheelwear::profile
