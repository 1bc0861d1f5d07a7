#include "sim/profile/profile.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace wheelwear::profile {
namespace {

// Limits of a plausible railway profile, far outside any real one: they catch files in metres or
// in other units, and corrupt coordinates.
constexpr double kMaxAbsCoordinateM = 1.0;
constexpr double kMinLateralSpanM = 0.010;
constexpr double kMaxLateralSpanM = 0.400;
constexpr double kMaxVerticalSpanM = 0.200;
constexpr double kMaxGapM = 0.020;  // between consecutive points

std::string Mm(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g mm", m * 1e3);
  return buf;
}

// Do segments p1-p2 and p3-p4 cross (proper intersection)?
bool Cross(double y1, double z1, double y2, double z2, double y3, double z3, double y4, double z4) {
  auto orient = [](double ay, double az, double by, double bz, double cy, double cz) {
    const double v = (by - ay) * (cz - az) - (bz - az) * (cy - ay);
    return v > 0 ? 1 : (v < 0 ? -1 : 0);
  };
  const int o1 = orient(y1, z1, y2, z2, y3, z3);
  const int o2 = orient(y1, z1, y2, z2, y4, z4);
  const int o3 = orient(y3, z3, y4, z4, y1, z1);
  const int o4 = orient(y3, z3, y4, z4, y2, z2);
  return o1 * o2 < 0 && o3 * o4 < 0;
}

}  // namespace

const char* KindName(ProfileKind kind) { return kind == ProfileKind::kWheel ? "wheel" : "rail"; }

std::optional<std::string> ValidateProfile(const Profile& p) {
  if (p.y_m.size() != p.z_m.size()) return "lateral and vertical coordinates differ in number";
  const size_t n = p.y_m.size();
  if (n < kMinPoints) {
    return "too few points: " + std::to_string(n) + " (at least " + std::to_string(kMinPoints) +
           ")";
  }
  if (n > kMaxPoints) {
    return "too many points: " + std::to_string(n) + " (at most " + std::to_string(kMaxPoints) +
           ")";
  }
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(p.y_m[i]) || !std::isfinite(p.z_m[i])) {
      return "point " + std::to_string(i + 1) + ": coordinate is not finite";
    }
    if (std::abs(p.y_m[i]) > kMaxAbsCoordinateM || std::abs(p.z_m[i]) > kMaxAbsCoordinateM) {
      return "point " + std::to_string(i + 1) + ": coordinate beyond 1000 mm (absurd dimension)";
    }
    if (i > 0 && !(p.y_m[i] > p.y_m[i - 1])) {
      return "point " + std::to_string(i + 1) + ": lateral coordinate not increasing";
    }
    if (i > 0 && std::hypot(p.y_m[i] - p.y_m[i - 1], p.z_m[i] - p.z_m[i - 1]) > kMaxGapM) {
      return "point " + std::to_string(i + 1) + ": gap of " +
             Mm(std::hypot(p.y_m[i] - p.y_m[i - 1], p.z_m[i] - p.z_m[i - 1])) +
             " to the previous point (at most 20 mm)";
    }
  }
  const double span_y = p.y_m.back() - p.y_m.front();
  const auto [zmin, zmax] = std::minmax_element(p.z_m.begin(), p.z_m.end());
  if (span_y < kMinLateralSpanM) return "lateral extent " + Mm(span_y) + " (absurd dimension)";
  if (span_y > kMaxLateralSpanM) return "lateral extent " + Mm(span_y) + " (absurd dimension)";
  if (*zmax - *zmin > kMaxVerticalSpanM) {
    return "vertical extent " + Mm(*zmax - *zmin) + " (absurd dimension)";
  }
  return std::nullopt;
}

ParseResult ParseProfileText(std::string_view text, ProfileKind kind, std::string name,
                             std::string source) {
  ParseResult result;
  Profile p;
  p.name = std::move(name);
  p.kind = kind;
  p.source = std::move(source);
  std::vector<int> lines;  // source line of each point, for messages
  int line_no = 0;
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (const size_t hash = line.find('#'); hash != std::string_view::npos) {
      line = line.substr(0, hash);
    }
    std::string clean(line);
    std::replace(clean.begin(), clean.end(), ',', ' ');
    std::replace(clean.begin(), clean.end(), '\t', ' ');
    std::replace(clean.begin(), clean.end(), '\r', ' ');
    std::istringstream fields(clean);
    std::vector<std::string> tokens;
    for (std::string t; fields >> t;) tokens.push_back(t);
    if (tokens.empty()) continue;
    auto fail = [&](const std::string& why) {
      result.error = "line " + std::to_string(line_no) + ": " + why;
      return result;
    };
    if (tokens.size() != 2) {
      return fail("expected two numbers, lateral and vertical in mm (got " +
                  std::to_string(tokens.size()) + " fields)");
    }
    double v[2];
    for (int k = 0; k < 2; ++k) {
      const std::string& t = tokens[static_cast<size_t>(k)];
      if (auto error = ParseNumber(t, &v[k])) return fail(*error);
    }
    if (p.y_m.size() >= kMaxPoints) {
      return fail("too many points (at most " + std::to_string(kMaxPoints) + ")");
    }
    p.y_m.push_back(v[0] * 1e-3);
    p.z_m.push_back(v[1] * 1e-3);
    lines.push_back(line_no);
    if (pos > text.size()) break;
  }
  return CheckParsedPoints(std::move(p), std::move(lines));
}

std::optional<std::string> ParseNumber(std::string_view token, double* out) {
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (first != last && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, *out);
  const char* why = ec == std::errc::result_out_of_range ? " is out of range"
                    : ec != std::errc() || ptr != last   ? " is not a number"
                    : !std::isfinite(*out)               ? " is not finite"
                                                         : nullptr;
  if (why == nullptr) return std::nullopt;
  // Appended, not "'" + std::string(token): GCC 12 at -O3 reports a bogus -Wrestrict for a
  // one-character literal prepended to a temporary string (GCC bug 105329).
  std::string message(1, '\'');
  message.append(token).append("'").append(why);
  return message;
}

ParseResult CheckParsedPoints(Profile p, std::vector<int> lines) {
  ParseResult result;
  // Decreasing order is accepted and stored increasing.
  if (p.y_m.size() >= 2 && p.y_m.back() < p.y_m.front()) {
    std::reverse(p.y_m.begin(), p.y_m.end());
    std::reverse(p.z_m.begin(), p.z_m.end());
    std::reverse(lines.begin(), lines.end());
  }
  for (size_t i = 1; i < p.y_m.size(); ++i) {
    if (p.y_m[i] > p.y_m[i - 1]) continue;
    // The curve turns back here. Say whether it goes on to cross itself (looking a bounded way
    // ahead) or merely reverses.
    const size_t ahead = std::min(p.y_m.size(), i + 1000);
    for (size_t j = i; j < ahead; ++j) {
      for (size_t k = 1; k + 1 < j; ++k) {
        if (Cross(p.y_m[k - 1], p.z_m[k - 1], p.y_m[k], p.z_m[k], p.y_m[j - 1], p.z_m[j - 1],
                  p.y_m[j], p.z_m[j])) {
          result.error = "line " + std::to_string(lines[j]) +
                         ": the curve crosses itself (self-intersecting profile)";
          return result;
        }
      }
    }
    result.error = "line " + std::to_string(lines[i]) +
                   ": lateral coordinate not monotonic (profiles are graphs z(y))";
    return result;
  }
  if (auto error = ValidateProfile(p)) {
    // Point numbers of ValidateProfile become line numbers here.
    std::string e = *error;
    if (e.rfind("point ", 0) == 0) {
      const size_t colon = e.find(':');
      const size_t index = std::stoul(e.substr(6, colon - 6)) - 1;
      e = "line " + std::to_string(lines[index]) + e.substr(colon);
    }
    result.error = e;
    return result;
  }
  result.profile = std::move(p);
  return result;
}

std::string FormatProfileText(const Profile& p) {
  std::ostringstream out;
  out << "# wheelwear profile: " << p.name << " (" << KindName(p.kind) << ")\n";
  if (!p.source.empty()) out << "# source: " << p.source << "\n";
  out << "# lateral y (mm, positive towards the field side), vertical z (mm, positive up);\n"
      << "# origin: "
      << (p.kind == ProfileKind::kWheel ? "tread datum on the taping line"
                                        : "top of the head on its centre line")
      << "\n";
  // std::to_chars prints as printf's %.6f does, several times faster (a run writes thousands of
  // profiles).
  std::string text = out.str();
  char line[64];
  for (size_t i = 0; i < p.y_m.size(); ++i) {
    char* end = std::to_chars(line, line + 30, p.y_m[i] * 1e3, std::chars_format::fixed, 6).ptr;
    *end++ = ' ';
    end = std::to_chars(end, line + 62, p.z_m[i] * 1e3, std::chars_format::fixed, 6).ptr;
    *end++ = '\n';
    text.append(line, end);
  }
  return text;
}

Profile Mirrored(const Profile& p) {
  Profile m = p;
  const size_t n = p.y_m.size();
  for (size_t i = 0; i < n; ++i) {
    m.y_m[i] = -p.y_m[n - 1 - i];
    m.z_m[i] = p.z_m[n - 1 - i];
  }
  return m;
}

double HeightAtM(const Profile& p, double y) { return HeightAtM(p.y_m, p.z_m, y); }

double HeightAtM(std::span<const double> ys, std::span<const double> zs, double y) {
  const auto it = std::lower_bound(ys.begin(), ys.end(), y);
  if (it == ys.begin()) return zs.front();
  if (it == ys.end()) return zs.back();
  const size_t k = static_cast<size_t>(it - ys.begin());
  const double t = (y - ys[k - 1]) / (ys[k] - ys[k - 1]);
  return zs[k - 1] + t * (zs[k] - zs[k - 1]);
}

std::vector<double> CircleCurvatures(const Profile& profile, double base_m) {
  const size_t n = profile.y_m.size();
  std::vector<double> arc(n, 0.0), out(n, 0.0);
  for (size_t i = 1; i < n; ++i) {
    arc[i] = arc[i - 1] +
             std::hypot(profile.y_m[i] - profile.y_m[i - 1], profile.z_m[i] - profile.z_m[i - 1]);
  }
  // The point at arc length s, between points k and k + 1 (k found by walking).
  const auto at = [&](double s, size_t* k, double* y, double* z) {
    while (*k + 2 < n && arc[*k + 1] < s) ++*k;
    while (*k > 0 && arc[*k] > s) --*k;
    const double len = arc[*k + 1] - arc[*k];
    const double t = len > 0 ? std::clamp((s - arc[*k]) / len, 0.0, 1.0) : 0.0;
    *y = profile.y_m[*k] + t * (profile.y_m[*k + 1] - profile.y_m[*k]);
    *z = profile.z_m[*k] + t * (profile.z_m[*k + 1] - profile.z_m[*k]);
  };
  size_t lo = 0, hi = 0;
  for (size_t i = 0; i < n && n >= 2; ++i) {
    if (arc[i] < base_m || arc[i] > arc[n - 1] - base_m) continue;
    double y1, z1, y3, z3;
    at(arc[i] - base_m, &lo, &y1, &z1);
    at(arc[i] + base_m, &hi, &y3, &z3);
    const double y2 = profile.y_m[i], z2 = profile.z_m[i];
    // Circumscribed circle: kappa = 2 cross / (|a| |b| |c|), signed by the turn's direction.
    const double cross = (y2 - y1) * (z3 - z1) - (z2 - z1) * (y3 - y1);
    const double abc =
        std::hypot(y2 - y1, z2 - z1) * std::hypot(y3 - y2, z3 - z2) * std::hypot(y3 - y1, z3 - z1);
    out[i] = abc > 0 ? 2 * cross / abc : 0.0;
  }
  return out;
}

}  // namespace wheelwear::profile
