// Profile files in the formats engineers exchange: SIMPACK .prw/.prr and MiniProf .whl/.ban,
// found from their content, read into our frame and written back.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/profile/builtin.h"
#include "sim/profile/formats.h"
#include "tests/support/test_data.h"

namespace wheelwear::profile {
namespace {

using ::testing::HasSubstr;

Profile ReadDataProfile(const std::string& relative, ProfileKind kind) {
  auto r = ParseProfile(testing::ReadDataText(relative), kind, relative, relative);
  if (!r.profile) throw testing::DataError(relative, r.error);
  return *std::move(r.profile);
}

// z of a profile at y, linear between its points.
double ZAt(const Profile& p, double y) {
  const auto it = std::lower_bound(p.y_m.begin(), p.y_m.end(), y);
  if (it == p.y_m.begin()) return p.z_m.front();
  if (it == p.y_m.end()) return p.z_m.back();
  const size_t i = static_cast<size_t>(it - p.y_m.begin());
  const double t = (y - p.y_m[i - 1]) / (p.y_m[i] - p.y_m[i - 1]);
  return p.z_m[i - 1] + t * (p.z_m[i] - p.z_m[i - 1]);
}

TEST(ProfileFormats, FoundFromTheContentNotTheName) {
  EXPECT_EQ(DetectProfileFormat(testing::ReadDataText("profiles/S1002_v3.prw")),
            ProfileFormat::kSimpack);
  EXPECT_EQ(DetectProfileFormat(testing::ReadDataText("profiles/UIC60_v3.prr")),
            ProfileFormat::kSimpack);
  EXPECT_EQ(DetectProfileFormat(testing::ReadDataText("en15302/RUIC519A.txt")),
            ProfileFormat::kText);
  EXPECT_EQ(DetectProfileFormat("ColumnDef=X,Y\n\n1 2\n"), ProfileFormat::kMiniProf);
  EXPECT_EQ(DetectProfileFormat("# a comment\n-70 9.5\n"), ProfileFormat::kText);
}

// The Manchester benchmark's S1002 in the SIMPACK format (mm, z down, mirrored, inverted order)
// against the EN 13715 definition of S1002, independent of it: the built-in s1002 is built from
// the standard's piecewise formulas (docs/references.md section 4). Every point within 1 um.
TEST(ProfileFormats, SimpackS1002LiesOnTheEn13715Definition) {
  const Profile wheel = ReadDataProfile("profiles/S1002_v3.prw", ProfileKind::kWheel);
  const Profile reference = *BuiltinProfile("s1002");
  ASSERT_EQ(wheel.y_m.size(), 399u);                    // 400 in the file, the first commented out
  EXPECT_NEAR(wheel.y_m.front(), -0.069612628, 1e-12);  // flange back side, mirrored
  EXPECT_NEAR(wheel.y_m.back(), 0.060, 1e-12);
  // The distance normal to the reference, |dz| cos(slope): near the flange back the flank is
  // almost vertical, and there the built-in's own 0.05 mm sampling is 2 um off vertically.
  double worst = 0;
  for (size_t i = 0; i < wheel.y_m.size(); ++i) {
    const double y = wheel.y_m[i], h = 1e-5;
    const double slope = (ZAt(reference, y + h) - ZAt(reference, y - h)) / (2 * h);
    worst =
        std::max(worst, std::abs(wheel.z_m[i] - ZAt(reference, y)) / std::sqrt(1 + slope * slope));
  }
  EXPECT_LT(worst, 1e-6);
  // The flange tip, 28 mm below the tread datum at S = -55 mm.
  EXPECT_NEAR(*std::min_element(wheel.z_m.begin(), wheel.z_m.end()), -0.028, 1e-6);
}

// The benchmark's UIC 60, already inclined 1:40, against the built-in UIC 60 head
// (docs/references.md section 4: R300, R80, R13 and 1:20 side faces [B]). Turned back by
// atan(1/40) and centred on its width 14 mm below the top (where rail gauge is measured), it
// lies within 0.05 mm of the built-in head over +/-30 mm and is 72 mm wide there. Read mirrored
// or with z up, the turn would double the inclination instead and miss by over 1 mm.
TEST(ProfileFormats, SimpackUic60MatchesTheBuiltinHeadOnceUninclined) {
  const Profile canted = ReadDataProfile("profiles/UIC60_v3.prr", ProfileKind::kRail);
  const Profile reference = *BuiltinProfile("uic60");
  const double a = -std::atan(1.0 / 40.0);
  Profile rail = canted;
  for (size_t i = 0; i < rail.y_m.size(); ++i) {
    rail.y_m[i] = std::cos(a) * canted.y_m[i] - std::sin(a) * canted.z_m[i];
    rail.z_m[i] = std::sin(a) * canted.y_m[i] + std::cos(a) * canted.z_m[i];
  }
  ASSERT_TRUE(std::is_sorted(rail.y_m.begin(), rail.y_m.end()));
  const double top = *std::max_element(rail.z_m.begin(), rail.z_m.end());
  std::vector<double> sides;  // where the head crosses 14 mm below its top
  for (size_t i = 1; i < rail.y_m.size(); ++i) {
    const double z0 = rail.z_m[i - 1] - (top - 0.014), z1 = rail.z_m[i] - (top - 0.014);
    if (z0 * z1 < 0) {
      sides.push_back(rail.y_m[i - 1] + z0 / (z0 - z1) * (rail.y_m[i] - rail.y_m[i - 1]));
    }
  }
  ASSERT_EQ(sides.size(), 2u);
  EXPECT_NEAR(sides[1] - sides[0], 0.072, 0.1e-3);
  const double centre = 0.5 * (sides[0] + sides[1]);
  double worst = 0;
  int compared = 0;
  for (size_t i = 0; i < rail.y_m.size(); ++i) {
    const double y = rail.y_m[i] - centre;
    if (std::abs(y) > 0.030) continue;
    worst = std::max(worst, std::abs(rail.z_m[i] - top - ZAt(reference, y)));
    ++compared;
  }
  EXPECT_GT(compared, 150);
  EXPECT_LT(worst, 0.05e-3);
}

// The processing fields of a SIMPACK spline, in SIMPACK's order: shift, rotation (in the angle
// unit), y bounds (points outside dropped), z bounds (clipped), mirroring, inversion and the
// length unit; then z turned up. A straight line y = 2k mm (k = 0..39), z = 0, worked by hand:
// shifted by (-40, 5) mm and turned by 0.01 rad, (2k - 40, 5) becomes (c u - 5 s, s u + 5 c)
// with u = 2k - 40; y' in [-30, 20] mm keeps k = 6..30 (bounding before the turn would keep
// k = 5..30, mirroring before bounding k = 11..35); z' is clipped to [4.8, 5.1] mm; then
// y = -y' (mirror.y) and z = -z' (SIMPACK's z points down), in metres.
TEST(ProfileFormats, SimpackProcessingFieldsInTheirOrder) {
  std::string text =
      "header.begin\n  type = 1\nheader.end\nspline.begin\n"
      "  shift.y = -40\n  shift.z = 5\n  rotate = 0.5729577951308232  ! degrees\n"
      "  units.ang.f = 57.29577951308232\n  bound.y.min = -30\n  bound.y.max = 20\n"
      "  bound.z.min = 4.8\n  bound.z.max = 5.1\n  mirror.y = 1\n  mirror.z = 0\n"
      "  inversion = 1\n  units.len.f = 1000\n  comment = 'a line ! not a comment'\n"
      "  point.begin\n";
  for (int k = 0; k < 40; ++k) text += std::to_string(2 * k) + " 0 1.0\n";
  text += "  point.end\nspline.end\n";
  const auto r = ParseSimpackProfile(text, ProfileKind::kWheel, "w", "t");
  ASSERT_TRUE(r.profile) << r.error;
  const double c = std::cos(0.01), s = std::sin(0.01);
  std::vector<double> y, z;
  for (int k = 30; k >= 6; --k) {  // increasing y = -y'
    const double u = 2.0 * k - 40;
    y.push_back(-(c * u - 5 * s) * 1e-3);
    z.push_back(-std::clamp(s * u + 5 * c, 4.8, 5.1) * 1e-3);
  }
  ASSERT_EQ(r.profile->y_m.size(), y.size());
  for (size_t i = 0; i < y.size(); ++i) {
    EXPECT_NEAR(r.profile->y_m[i], y[i], 1e-12) << i;
    EXPECT_NEAR(r.profile->z_m[i], z[i], 1e-12) << i;
  }
}

TEST(ProfileFormats, BadSimpackFilesNameTheLineAndTheReason) {
  const std::string wheel = testing::ReadDataText("profiles/S1002_v3.prw");
  EXPECT_THAT(ParseProfile(wheel, ProfileKind::kRail, "w", "t").error,
              HasSubstr("line 12: header.type says a wheel profile, not a rail"));
  const std::string head = "header.begin\n type = 1\nheader.end\nspline.begin\n";
  const std::string points = "  point.begin\n1 2\n3 4\n  point.end\n";
  const struct {
    std::string text, error;
  } cases[] = {
      {head + "  units.len.f = 0\n" + points + "spline.end\n",
       "line 5: units.len.f must be positive"},
      {head + "  mirror.y = 2\n" + points + "spline.end\n", "line 5: mirror.y must be 0 or 1"},
      {head + "  shift.y = abc\n" + points + "spline.end\n",
       "line 5: shift.y: 'abc' is not a number"},
      {head + "  split.dist = 1\n" + points + "spline.end\n",
       "line 5: split.dist (split profiles) is not supported"},
      {head + "  point.begin\n1 2\n3\n  point.end\nspline.end\n",
       "line 7: expected a point: y, z and an optional weight (got 1 fields)"},
      {head + "  point.begin\n1 2\n", "line 7: the file ends inside the point section"},
      {head + "  curve.begin\n", "line 5: unexpected 'curve.begin'"},
      {"header.begin\n type = 3\nheader.end\n", "line 2: header.type must be 0 (rail) or 1"},
      {"spline.begin\nspline.end\n", "no point section"},
      {"spline.begin\nspline.end\nx = 1\n", "line 3: 'x' outside a section"},
      {head + points + "spline.end\n", "too few points"},
  };
  for (const auto& c : cases) {
    const auto r = ParseProfile(c.text, ProfileKind::kWheel, "w", "t");
    EXPECT_FALSE(r.profile) << c.text;
    EXPECT_THAT(r.error, HasSubstr(c.error)) << c.text;
    EXPECT_EQ(r.error.find('\n'), std::string::npos) << r.error;
  }
}

// MiniProf: X increases towards the track centre and Y up, in mm, in the columns ColumnDef names.
TEST(ProfileFormats, MiniProfColumnsAndOrientation) {
  std::string text = "ProgramName=MiniProf\nColumnDef=A,X,Y\nComment=x=y\n\n";
  for (int k = 0; k < 30; ++k) {
    text += "0.5, " + std::to_string(k - 15) + ", " + std::to_string(0.1 * k) + "\n";
  }
  const auto r = ParseProfile(text, ProfileKind::kRail, "r", "t");
  ASSERT_TRUE(r.profile) << r.error;
  ASSERT_EQ(r.profile->y_m.size(), 30u);
  // y = -X: increasing y runs from X = 14 down to X = -15.
  EXPECT_NEAR(r.profile->y_m.front(), -0.014, 1e-12);
  EXPECT_NEAR(r.profile->z_m.front(), 2.9e-3, 1e-12);
  EXPECT_NEAR(r.profile->y_m.back(), 0.015, 1e-12);
  EXPECT_NEAR(r.profile->z_m.back(), 0.0, 1e-12);
  EXPECT_THAT(
      ParseProfile("ColumnDef=X,Y\nno equals sign\n\n1 2\n", ProfileKind::kRail, "r", "t").error,
      HasSubstr("line 2: expected 'Key=Value' in the header"));
  EXPECT_THAT(ParseProfile("ColumnDef=X,Y\n\n1 2\n3\n", ProfileKind::kRail, "r", "t").error,
              HasSubstr("line 4: expected at least 2 columns (got 1)"));
  EXPECT_THAT(ParseProfile("ColumnDef=A,B\n\n1 2\n", ProfileKind::kRail, "r", "t").error,
              HasSubstr("line 1: ColumnDef names no X and Y columns"));
  EXPECT_THAT(ParseProfile("ColumnDef=X,Y\n\n", ProfileKind::kRail, "r", "t").error,
              HasSubstr("no points"));
}

// Every format written reads back, from its content alone, to the same points within 1e-9 m.
TEST(ProfileFormats, EveryFormatRoundTrips) {
  for (const char* name : {"s1002", "aar-1in20", "uic60", "rail-132re"}) {
    const Profile p = *BuiltinProfile(name);
    for (ProfileFormat f :
         {ProfileFormat::kText, ProfileFormat::kSimpack, ProfileFormat::kMiniProf}) {
      const std::string text = FormatProfile(p, f);
      EXPECT_EQ(DetectProfileFormat(text), f) << name << " " << FormatName(f);
      const auto r = ParseProfile(text, p.kind, p.name, "copy");
      ASSERT_TRUE(r.profile) << name << " " << FormatName(f) << ": " << r.error;
      ASSERT_EQ(r.profile->y_m.size(), p.y_m.size());
      for (size_t i = 0; i < p.y_m.size(); ++i) {
        ASSERT_NEAR(r.profile->y_m[i], p.y_m[i], 1e-9) << name << " " << FormatName(f);
        ASSERT_NEAR(r.profile->z_m[i], p.z_m[i], 1e-9) << name << " " << FormatName(f);
      }
    }
  }
  EXPECT_EQ(FormatFromName("simpack"), ProfileFormat::kSimpack);
  EXPECT_EQ(FormatFromName("miniprof"), ProfileFormat::kMiniProf);
  EXPECT_EQ(FormatFromName("text"), ProfileFormat::kText);
  EXPECT_FALSE(FormatFromName("prw"));
}

}  // namespace
}  // namespace wheelwear::profile
