#include "sim/profile/formats.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <map>
#include <vector>

namespace wheelwear::profile {
namespace {

std::string_view Trim(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

// The lines of a text, numbered from 1.
std::vector<std::string_view> Lines(std::string_view text) {
  std::vector<std::string_view> lines;
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    lines.push_back(text.substr(pos, end - pos));
    pos = end + 1;
  }
  return lines;
}

// Fields separated by blanks, tabs or commas.
std::vector<std::string_view> Fields(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() &&
           (line[i] == ' ' || line[i] == '\t' || line[i] == ',' || line[i] == '\r')) {
      ++i;
    }
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != ',' &&
           line[i] != '\r') {
      ++i;
    }
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

// A SIMPACK line without its comment: '!' outside a quoted string starts one.
std::string_view StripSimpackComment(std::string_view line) {
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '\'') quoted = !quoted;
    if (line[i] == '!' && !quoted) return line.substr(0, i);
  }
  return line;
}

struct RawPoint {
  double y, z;
  int line;
};

std::string LineError(int line, const std::string& why) {
  return "line " + std::to_string(line) + ": " + why;
}

ParseResult Failed(std::string error) {
  ParseResult r;
  r.error = std::move(error);
  return r;
}

// Points already in metres and in our frame, in file order: checked and stored increasing.
ParseResult Finish(const std::vector<RawPoint>& points, ProfileKind kind, std::string name,
                   std::string source) {
  Profile p;
  p.name = std::move(name);
  p.kind = kind;
  p.source = std::move(source);
  std::vector<int> lines;
  for (const RawPoint& q : points) {
    p.y_m.push_back(q.y);
    p.z_m.push_back(q.z);
    lines.push_back(q.line);
  }
  return CheckParsedPoints(std::move(p), std::move(lines));
}

// The keys of the spline section whose values the reader uses, with SIMPACK's defaults.
const std::map<std::string, double, std::less<>>& SplineDefaults() {
  static const auto* defaults = new std::map<std::string, double, std::less<>>{
      {"approx.smooth", 0}, {"point.dist.min", 0}, {"shift.y", 0},     {"shift.z", 0},
      {"rotate", 0},        {"bound.y.min", 0},    {"bound.y.max", 0}, {"bound.z.min", 0},
      {"bound.z.max", 0},   {"mirror.y", 0},       {"mirror.z", 0},    {"inversion", 0},
      {"units.len.f", 1},   {"units.ang.f", 1},    {"split.dist", 0},  {"type", 0},
      {"file.mtime", 0}};
  return *defaults;
}

void AppendFixed(std::string* out, double v) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 6);
  out->append(buf, r.ptr);
}

// A name or source on one line: control characters become blanks.
std::string OneLine(std::string s) {
  for (char& c : s) {
    if (static_cast<unsigned char>(c) < 0x20) c = ' ';
  }
  return s;
}

std::string FormatSimpack(const Profile& p) {
  std::string name = OneLine(p.name);
  std::replace(name.begin(), name.end(), '\'', '"');
  std::string out = "! SIMPACK rail-wheel profile written by wheelwear: " + name + " (" +
                    KindName(p.kind) + ")\n";
  if (!p.source.empty()) out += "! source: " + OneLine(p.source) + "\n";
  out += "header.begin\n  version = 1\n  type = ";
  out += p.kind == ProfileKind::kWheel ? "1" : "0";
  out += "\nheader.end\nspline.begin\n  approx.smooth = 0\n  comment = '" + name +
         "'\n  shift.y = 0\n  shift.z = 0\n  rotate = 0\n  mirror.y = 0\n  mirror.z = 0\n"
         "  inversion = 0\n  units.len.f = 1000\n  units.ang.f = 1\n  point.begin\n";
  for (size_t i = 0; i < p.y_m.size(); ++i) {
    out += "    ";
    AppendFixed(&out, p.y_m[i] * 1e3);
    out += ' ';
    AppendFixed(&out, -p.z_m[i] * 1e3);  // SIMPACK's z points down
    out += '\n';
  }
  out += "  point.end\nspline.end\n";
  return out;
}

std::string FormatMiniProf(const Profile& p) {
  std::string out =
      "ProgramName=wheelwear\nComment=" + OneLine(p.name) + " (" + KindName(p.kind) + ")";
  if (!p.source.empty()) out += ", " + OneLine(p.source);
  out += "\nColumnDef=X,Y\nXYPoints=" + std::to_string(p.y_m.size()) + "\n\n";
  // X increases towards the track centre: the reverse of our y.
  for (size_t k = p.y_m.size(); k-- > 0;) {
    AppendFixed(&out, -p.y_m[k] * 1e3);
    out += ' ';
    AppendFixed(&out, p.z_m[k] * 1e3);
    out += '\n';
  }
  return out;
}

}  // namespace

const char* FormatName(ProfileFormat format) {
  switch (format) {
    case ProfileFormat::kText:
      return "text";
    case ProfileFormat::kSimpack:
      return "simpack";
    case ProfileFormat::kMiniProf:
      return "miniprof";
  }
  return "text";
}

std::optional<ProfileFormat> FormatFromName(std::string_view name) {
  for (ProfileFormat f :
       {ProfileFormat::kText, ProfileFormat::kSimpack, ProfileFormat::kMiniProf}) {
    if (name == FormatName(f)) return f;
  }
  return std::nullopt;
}

ProfileFormat DetectProfileFormat(std::string_view text) {
  bool first = true;
  for (std::string_view line : Lines(text)) {
    const std::string_view s = Trim(StripSimpackComment(line));
    if (s == "header.begin" || s == "spline.begin") return ProfileFormat::kSimpack;
    if (s.empty() || s.front() == '#') continue;
    if (first) {
      first = false;
      // "Key=Value": a word, then '='.
      const size_t eq = s.find('=');
      if (eq != std::string_view::npos && eq > 0 &&
          std::all_of(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(eq), [](char c) {
            return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == ' ';
          })) {
        return ProfileFormat::kMiniProf;
      }
      if (s.find("MINIPROF") != std::string_view::npos || s == "[FileInfo]") {
        return ProfileFormat::kMiniProf;
      }
    }
  }
  return ProfileFormat::kText;
}

ParseResult ParseProfile(std::string_view text, ProfileKind kind, std::string name,
                         std::string source) {
  switch (DetectProfileFormat(text)) {
    case ProfileFormat::kSimpack:
      return ParseSimpackProfile(text, kind, std::move(name), std::move(source));
    case ProfileFormat::kMiniProf:
      return ParseMiniProfProfile(text, kind, std::move(name), std::move(source));
    case ProfileFormat::kText:
      break;
  }
  return ParseProfileText(text, kind, std::move(name), std::move(source));
}

ParseResult ParseSimpackProfile(std::string_view text, ProfileKind kind, std::string name,
                                std::string source) {
  enum class Section { kNone, kHeader, kSpline, kPoint };
  const auto section_name = [](Section s) {
    return s == Section::kHeader ? "header" : s == Section::kSpline ? "spline" : "point";
  };
  Section section = Section::kNone;
  bool had_points_section = false;
  std::map<std::string, double, std::less<>> spline = SplineDefaults();
  std::vector<RawPoint> points;
  int line_no = 0;
  for (std::string_view raw : Lines(text)) {
    ++line_no;
    const std::string_view s = Trim(StripSimpackComment(raw));
    if (s.empty()) continue;
    const auto fail = [&](const std::string& why) { return Failed(LineError(line_no, why)); };
    if (s.size() > 6 && s.substr(s.size() - 6) == ".begin") {
      const std::string_view what = s.substr(0, s.size() - 6);
      if (section == Section::kNone && what == "header") {
        section = Section::kHeader;
      } else if (section == Section::kNone && what == "spline") {
        section = Section::kSpline;
      } else if (section == Section::kSpline && what == "point") {
        if (had_points_section) return fail("a second point section");
        section = Section::kPoint;
        had_points_section = true;
      } else {
        return fail("unexpected '" + std::string(s) + "'");
      }
      continue;
    }
    if (s.size() > 4 && s.substr(s.size() - 4) == ".end") {
      const std::string_view what = s.substr(0, s.size() - 4);
      if (section == Section::kNone || what != section_name(section)) {
        return fail("unexpected '" + std::string(s) + "'");
      }
      section = section == Section::kPoint ? Section::kSpline : Section::kNone;
      continue;
    }
    if (section == Section::kPoint) {
      const auto fields = Fields(s);
      if (fields.size() != 2 && fields.size() != 3) {
        return fail("expected a point: y, z and an optional weight (got " +
                    std::to_string(fields.size()) + " fields)");
      }
      double y = 0, z = 0, weight = 1;
      if (auto e = ParseNumber(fields[0], &y)) return fail(*e);
      if (auto e = ParseNumber(fields[1], &z)) return fail(*e);
      if (fields.size() == 3) {
        if (auto e = ParseNumber(fields[2], &weight)) return fail(*e);
      }
      if (points.size() >= kMaxPoints) {
        return fail("too many points (at most " + std::to_string(kMaxPoints) + ")");
      }
      points.push_back({y, z, line_no});
      continue;
    }
    const size_t eq = s.find('=');
    if (eq == std::string_view::npos) return fail("expected 'keyword = value'");
    const std::string key(Trim(s.substr(0, eq)));
    const std::string_view value = Trim(s.substr(eq + 1));
    if (section == Section::kNone) return fail("'" + key + "' outside a section");
    const bool used =
        section == Section::kHeader ? (key == "type" || key == "version") : spline.count(key) > 0;
    if (!used) continue;  // names, comments and fields of no effect on the points
    double v = 0;
    if (auto e = ParseNumber(value, &v)) return fail(key + ": " + *e);
    if (section == Section::kHeader) {
      if (key == "type") {
        if (v != 0 && v != 1) return fail("header.type must be 0 (rail) or 1 (wheel)");
        const ProfileKind file_kind = v == 1 ? ProfileKind::kWheel : ProfileKind::kRail;
        if (file_kind != kind) {
          return fail(std::string("header.type says a ") + KindName(file_kind) +
                      " profile, not a " + KindName(kind));
        }
      }
      continue;
    }
    if ((key == "units.len.f" || key == "units.ang.f") && !(v > 0)) {
      return fail(key + " must be positive");
    }
    if ((key == "mirror.y" || key == "mirror.z" || key == "inversion") && v != 0 && v != 1) {
      return fail(key + " must be 0 or 1");
    }
    if (key == "split.dist" && v > 0) return fail("split.dist (split profiles) is not supported");
    spline[key] = v;
  }
  if (section != Section::kNone) {
    return Failed(LineError(
        line_no, std::string("the file ends inside the ") + section_name(section) + " section"));
  }
  if (!had_points_section) return Failed("no point section (point.begin ... point.end)");

  // SIMPACK's processing, in its order (formats.h).
  const auto field = [&spline](const char* key) { return spline.find(key)->second; };
  if (const double d = field("point.dist.min"); d > 0 && !points.empty()) {
    std::vector<RawPoint> kept = {points.front()};
    for (size_t i = 1; i < points.size(); ++i) {
      if (std::abs(points[i].y - kept.back().y) > d) kept.push_back(points[i]);
    }
    points = std::move(kept);
  }
  const double angle = field("rotate") / field("units.ang.f");
  const double c = std::cos(angle), sn = std::sin(angle);
  const double shift_y = field("shift.y"), shift_z = field("shift.z");
  for (RawPoint& q : points) {
    const double y = q.y + shift_y, z = q.z + shift_z;
    q.y = c * y - sn * z;
    q.z = sn * y + c * z;
  }
  if (const double lo = field("bound.y.min"), hi = field("bound.y.max"); lo < hi) {
    std::erase_if(points, [&](const RawPoint& q) { return q.y < lo || q.y > hi; });
  }
  if (const double lo = field("bound.z.min"), hi = field("bound.z.max"); lo < hi) {
    for (RawPoint& q : points) q.z = std::clamp(q.z, lo, hi);
  }
  const double to_m = 1.0 / field("units.len.f");
  const double my = field("mirror.y") == 1 ? -1.0 : 1.0;
  const double mz = field("mirror.z") == 1 ? -1.0 : 1.0;
  for (RawPoint& q : points) {
    q.y = my * q.y * to_m;
    q.z = -mz * q.z * to_m;  // SIMPACK's z points down, ours up
  }
  if (field("inversion") == 1) std::reverse(points.begin(), points.end());
  return Finish(points, kind, std::move(name), std::move(source));
}

ParseResult ParseMiniProfProfile(std::string_view text, ProfileKind kind, std::string name,
                                 std::string source) {
  size_t x_column = 0, y_column = 1;
  bool in_header = true;
  std::vector<RawPoint> points;
  int line_no = 0;
  for (std::string_view raw : Lines(text)) {
    ++line_no;
    const std::string_view s = Trim(raw);
    const auto fail = [&](const std::string& why) { return Failed(LineError(line_no, why)); };
    if (in_header) {
      if (s.empty()) {
        in_header = false;  // the data start after the first blank line
        continue;
      }
      if (s == "[FileInfo]" || s.find("MINIPROF") != std::string_view::npos) {
        return fail("this kind of MiniProf file (.mpt or the old format) is not supported");
      }
      const size_t eq = s.find('=');
      if (eq == std::string_view::npos) return fail("expected 'Key=Value' in the header");
      if (Trim(s.substr(0, eq)) != "ColumnDef") continue;
      const auto columns = Fields(s.substr(eq + 1));
      const auto find = [&](std::string_view c) {
        return static_cast<size_t>(std::find(columns.begin(), columns.end(), c) - columns.begin());
      };
      x_column = find("X");
      y_column = find("Y");
      if (x_column >= columns.size() || y_column >= columns.size()) {
        return fail("ColumnDef names no X and Y columns");
      }
      continue;
    }
    if (s.empty()) continue;
    const auto fields = Fields(s);
    if (fields.size() <= std::max(x_column, y_column)) {
      return fail("expected at least " + std::to_string(std::max(x_column, y_column) + 1) +
                  " columns (got " + std::to_string(fields.size()) + ")");
    }
    double x = 0, y = 0;
    if (auto e = ParseNumber(fields[x_column], &x)) return fail(*e);
    if (auto e = ParseNumber(fields[y_column], &y)) return fail(*e);
    if (points.size() >= kMaxPoints) {
      return fail("too many points (at most " + std::to_string(kMaxPoints) + ")");
    }
    points.push_back({-x * 1e-3, y * 1e-3, line_no});  // X towards the track centre, in mm
  }
  if (points.empty()) return Failed("no points (they follow the header after a blank line)");
  return Finish(points, kind, std::move(name), std::move(source));
}

std::string FormatProfile(const Profile& profile, ProfileFormat format) {
  switch (format) {
    case ProfileFormat::kSimpack:
      return FormatSimpack(profile);
    case ProfileFormat::kMiniProf:
      return FormatMiniProf(profile);
    case ProfileFormat::kText:
      break;
  }
  return FormatProfileText(profile);
}

}  // namespace wheelwear::profile
