// wheelwear geometry, conicity and profiles through the real binary: structure of the JSON and
// CSV outputs (keys, columns with units, counts), the plot, and the error paths.
#include <cmath>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/integration/process.h"
#include "tests/support/test_data.h"

namespace wheelwear::testing {
namespace {

using ::testing::HasSubstr;

CommandResult Cli(std::vector<std::string> args) {
  args.insert(args.begin(), WHEELWEAR_BINARY);
  return RunCommand(args);
}

TEST(CliGeometry, JsonHasTheDocumentedStructure) {
  const auto r =
      Cli({"geometry", "--wheel", "aar-1in20", "--rail", "rail-132re", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 301u);  // +/-15 mm in 0.1 mm
  for (const auto& row : {j["rows"][0], j["rows"][150], j["rows"][300]}) {
    for (const char* k : {"y_w_m", "roll_rad", "delta_r_m"}) EXPECT_TRUE(row.contains(k)) << k;
    for (const char* side : {"left", "right"}) {
      for (const char* k : {"rolling_radius_m", "contact_angle_rad", "wheel_y_m", "rail_y_m",
                            "flange_contact", "two_point"}) {
        EXPECT_TRUE(row[side].contains(k)) << side << "." << k;
      }
    }
  }
  EXPECT_NEAR(j["rows"][150]["y_w_m"].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(j["rows"][0]["y_w_m"].get<double>(), -0.015, 1e-12);
  EXPECT_TRUE(j["flange_contact_onset_m"].contains("left"));
  EXPECT_TRUE(j["flange_contact_onset_m"].contains("right"));
  // A 1:20 taper (Klingel's cone, tan(gamma_e) = 1/20): equivalent conicity near 0.05 on the
  // tread.
  ASSERT_FALSE(j["equivalent_conicity"].empty());
  const auto& first = j["equivalent_conicity"][0];
  EXPECT_NEAR(first["amplitude_m"].get<double>(), 0.001, 1e-12);
  EXPECT_NEAR(first["conicity"].get<double>(), 0.05, 0.005);
}

// A regression check of a calibration, not a validation: the AAR 1:20 built-in's crest length
// (0.585 in, sim/profile/builtin.cc), its one free dimension, was fitted so that on the 132 RE rail
// with the thesis' gauges the flange contact begins at the thesis' 0.29 in of shift (section 3.6).
// This checks that the fit still holds through the CLI, on both sides alike.
TEST(CliGeometry, CalibrationRegressionAarFlangeOnsetAtTheThesis029In) {
  const auto r =
      Cli({"geometry", "--wheel", "aar-1in20", "--rail", "rail-132re", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double onset_left = j["flange_contact_onset_m"]["left"].get<double>();
  EXPECT_NEAR(onset_left / 0.0254, 0.29, 0.01);
  EXPECT_NEAR(j["flange_contact_onset_m"]["right"].get<double>(), onset_left, 1e-6);
}

// --no-roll holds the wheelset level: roll 0 in every row, the same contact at the centre, and
// a smaller rolling radius difference far out, where the roll brings the flange nearer.
TEST(CliGeometry, NoRollHoldsTheWheelsetLevel) {
  const auto level = Cli({"geometry", "--wheel", "s1002", "--rail", "uic60", "--setup", "en",
                          "--no-roll", "--format", "json"});
  const auto rolling =
      Cli({"geometry", "--wheel", "s1002", "--rail", "uic60", "--setup", "en", "--format", "json"});
  ASSERT_EQ(level.exit_code, 0) << level.err;
  ASSERT_EQ(rolling.exit_code, 0) << rolling.err;
  const auto l = nlohmann::json::parse(level.out).at("rows");
  const auto r = nlohmann::json::parse(rolling.out).at("rows");
  ASSERT_EQ(l.size(), r.size());
  for (const auto& row : l) EXPECT_EQ(row.at("roll_rad").get<double>(), 0.0);
  const size_t centre = l.size() / 2;
  EXPECT_NEAR(l[centre].at("delta_r_m").get<double>(), r[centre].at("delta_r_m").get<double>(),
              1e-6);
  const size_t far = centre + 60;  // +6 mm
  EXPECT_NEAR(l[far].at("y_w_m").get<double>(), 0.006, 1e-9);
  EXPECT_LT(l[far].at("delta_r_m").get<double>(), r[far].at("delta_r_m").get<double>());
}

// `profiles measure`: the new S1002's EN 15313 measures against its design values (EN 13715:
// Sh 28 mm, Sd 32.5 mm, qR about 10.8 mm); its equivalent conicity at 3 mm on UIC60 1:40 is the
// `geometry --setup en` command's at the same amplitude; the AAR 1:20 cone's is 1/20 (a cone's
// conicity is its slope, until the flange). A rail is refused with one line.
TEST(CliGeometry, ProfilesMeasureGivesTheDesignValuesAndTheConicity) {
  const auto r = Cli({"profiles", "measure", "s1002", "--rail", "uic60", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = nlohmann::json::parse(r.out);
  EXPECT_EQ(m["family"], "en");
  EXPECT_NEAR(m["sh_m"].get<double>(), 0.028, 1e-6);
  EXPECT_NEAR(m["sd_m"].get<double>(), 0.0325, 1e-5);
  EXPECT_NEAR(m["qr_m"].get<double>(), 0.0108, 2e-4);
  // The AAR gauge reads the thickness 3/8 in (9.525 mm) out instead of 10 mm: a little thicker.
  EXPECT_GT(m["aar_flange_thickness_m"].get<double>(), m["sd_m"].get<double>());
  const auto g =
      Cli({"geometry", "--wheel", "s1002", "--rail", "uic60", "--setup", "en", "--format", "json"});
  ASSERT_EQ(g.exit_code, 0) << g.err;
  double at_3mm = 0;
  const auto geometry = nlohmann::json::parse(g.out);
  for (const auto& c : geometry["equivalent_conicity"]) {
    if (std::abs(c["amplitude_m"].get<double>() - 3e-3) < 1e-9) at_3mm = c["conicity"];
  }
  ASSERT_GT(at_3mm, 0.0);
  EXPECT_NEAR(m["equivalent_conicity_3mm"].get<double>(), at_3mm, 1e-12);

  const auto a = Cli({"profiles", "measure", "aar-1in20", "--rail", "rail-132re", "--json"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto am = nlohmann::json::parse(a.out);
  EXPECT_EQ(am["family"], "aar");
  EXPECT_NEAR(am["equivalent_conicity_3mm"].get<double>(), 0.05, 0.005);
  // Neither new flank (70 deg) is worn vertical.
  EXPECT_EQ(m["vertical_flange_m"].get<double>(), 0.0);
  EXPECT_EQ(am["vertical_flange_m"].get<double>(), 0.0);

  const auto bad = Cli({"profiles", "measure", "uic60"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err, "wheelwear: PROFILE: uic60 is a rail profile, not a wheel\n");
}

TEST(CliGeometry, CsvColumnsCarryUnits) {
  const auto r = Cli({"geometry", "--wheel", "s1002", "--rail", "uic60", "--setup", "en",
                      "--max-shift-m", "0.005"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string header;
  std::getline(lines, header);
  EXPECT_EQ(header.rfind("y_w_m,roll_rad,vertical_m,delta_r_m,left_rolling_radius_m,", 0), 0u);
  std::stringstream cols(header);
  int columns = 0;
  for (std::string c; std::getline(cols, c, ',');) {
    ++columns;
    const bool unit = c.ends_with("_m") || c.ends_with("_rad") || c.ends_with("_contact") ||
                      c.ends_with("_point");
    EXPECT_TRUE(unit) << c;
  }
  int rows = 0;
  for (std::string line; std::getline(lines, line);) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ',') + 1, columns) << line;
  }
  EXPECT_EQ(rows, 101);
}

TEST(CliGeometry, PlotIsAnSvgWithTheConstraintFunctions) {
  TempDir dir;
  const auto svg = (dir.path() / "fig8.svg").string();
  const auto r = Cli({"geometry", "--format", "json", "--plot", svg});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto check = SvgOutline(svg);
  ASSERT_EQ(check.exit_code, 0) << check.err;
  EXPECT_THAT(check.out, HasSubstr("delta r"));
  EXPECT_THAT(check.out, HasSubstr("roll"));
  EXPECT_THAT(check.out, HasSubstr("contact angle (deg)"));
  EXPECT_THAT(check.out, HasSubstr("wheelset lateral shift y_w (mm)"));
}

// From the EN 15302 case E1 Delta r file (one column, y from -6.8 mm): within the Annex F band
// of the reference at 3 mm (reference_E1.txt: 0.189).
TEST(CliConicity, FromAReferenceDeltaRFile) {
  const auto r =
      Cli({"conicity", "--delta-r", DataFile("en15302/delta_r_E1.txt"), "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  bool found = false;
  for (const auto& p : j) {
    if (std::abs(p["amplitude_m"].get<double>() - 0.003) < 1e-9) {
      found = true;
      EXPECT_NEAR(p["conicity"].get<double>(), 0.189, std::min(0.05, 0.5 * 0.189));
    }
  }
  EXPECT_TRUE(found);
}

TEST(CliConicity, TwoColumnFileAndBadFiles) {
  TempDir dir;
  const auto file = (dir.path() / "dr.txt").string();
  {
    std::ofstream out(file);
    for (int i = -50; i <= 50; ++i) out << 0.1 * i << " " << 2 * 0.2 * 0.1 * i << "\n";
  }
  auto r = Cli({"conicity", "--delta-r", file, "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_FALSE(j.empty());
  EXPECT_NEAR(j[0]["conicity"].get<double>(), 0.2, 1e-4);  // a cone of 0.2: Klingel

  const auto bad = (dir.path() / "bad.txt").string();
  std::ofstream(bad) << "0 0\n0.1 x\n";
  r = Cli({"conicity", "--delta-r", bad});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("line 2: 'x' is not a finite number"));
  r = Cli({"conicity", "--delta-r", (dir.path() / "missing.txt").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("cannot read"));
}

TEST(CliProfiles, BuiltinListAndShowRoundTrip) {
  const auto list = Cli({"profiles", "builtin"});
  ASSERT_EQ(list.exit_code, 0) << list.err;
  for (const char* name : {"aar-1in20", "heumann", "s1002", "rail-132re", "uic60"}) {
    EXPECT_THAT(list.out, HasSubstr(name));
  }
  const auto show = Cli({"profiles", "show", "s1002", "--format", "txt"});
  ASSERT_EQ(show.exit_code, 0) << show.err;
  EXPECT_THAT(show.out, HasSubstr("# wheelwear profile: s1002 (wheel)"));
  // The printed profile imports again, as a file, into the geometry command.
  TempDir dir;
  const auto file = (dir.path() / "s1002.txt").string();
  std::ofstream(file) << show.out;
  const auto from_file = Cli({"geometry", "--wheel", file, "--rail", "uic60", "--setup", "en",
                              "--format", "json", "--max-shift-m", "0.002"});
  const auto builtin = Cli({"geometry", "--wheel", "s1002", "--rail", "uic60", "--setup", "en",
                            "--format", "json", "--max-shift-m", "0.002"});
  ASSERT_EQ(from_file.exit_code, 0) << from_file.err;
  const auto a = nlohmann::json::parse(from_file.out)["rows"];
  const auto b = nlohmann::json::parse(builtin.out)["rows"];
  ASSERT_EQ(a.size(), b.size());
  // The text format keeps 1 nm (6 decimals in mm); Delta r follows to within 10 nm.
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i]["delta_r_m"].get<double>(), b[i]["delta_r_m"].get<double>(), 1e-8);
  }
}

// Profile files in the SIMPACK and MiniProf formats, found from their content: shown in any
// format, converted, and used by the geometry command. The SIMPACK S1002 and UIC 60 are the
// Manchester benchmark's (tests/data/profiles).
TEST(CliProfiles, SimpackAndMiniProfFilesConvertAndServeTheGeometry) {
  const std::string prw = DataFile("profiles/S1002_v3.prw");
  const std::string prr = DataFile("profiles/UIC60_v3.prr");
  const auto as_json = Cli({"profiles", "show", prw, "--kind", "wheel", "--format", "json"});
  ASSERT_EQ(as_json.exit_code, 0) << as_json.err;
  const auto simpack = nlohmann::json::parse(as_json.out);
  ASSERT_EQ(simpack["y_m"].size(), 399u);
  EXPECT_NEAR(simpack["y_m"][0].get<double>(), -0.069612628, 1e-12);
  EXPECT_EQ(simpack["kind"], "wheel");

  TempDir dir;
  const auto whl = (dir.path() / "s1002-copy.txt").string();  // the name says nothing
  const auto to_miniprof =
      Cli({"profiles", "show", prw, "--kind", "wheel", "--format", "miniprof"});
  ASSERT_EQ(to_miniprof.exit_code, 0) << to_miniprof.err;
  std::ofstream(whl) << to_miniprof.out;
  const auto back = Cli({"profiles", "show", whl, "--kind", "wheel", "--format", "json"});
  ASSERT_EQ(back.exit_code, 0) << back.err;
  const auto miniprof = nlohmann::json::parse(back.out);
  ASSERT_EQ(miniprof["y_m"].size(), simpack["y_m"].size());
  for (size_t i = 0; i < miniprof["y_m"].size(); ++i) {
    EXPECT_NEAR(miniprof["y_m"][i].get<double>(), simpack["y_m"][i].get<double>(), 1e-9);
    EXPECT_NEAR(miniprof["z_m"][i].get<double>(), simpack["z_m"][i].get<double>(), 1e-9);
  }

  // The benchmark's rail is already inclined 1:40: no cant is added.
  const auto g = Cli({"geometry", "--wheel", whl, "--rail", prr, "--setup", "en", "--cant-rad", "0",
                      "--format", "json", "--max-shift-m", "0.005"});
  ASSERT_EQ(g.exit_code, 0) << g.err;
  EXPECT_EQ(nlohmann::json::parse(g.out)["rows"].size(), 101u);

  const auto wrong_kind = Cli({"profiles", "show", prw, "--kind", "rail"});
  EXPECT_EQ(wrong_kind.exit_code, 2);
  EXPECT_THAT(wrong_kind.err, HasSubstr("line 12: header.type says a wheel profile, not a rail"));
  const auto no_kind = Cli({"profiles", "show", prw});
  EXPECT_EQ(no_kind.exit_code, 2);
  EXPECT_THAT(no_kind.err, HasSubstr("--kind"));
  const auto bad = (dir.path() / "bad.prw").string();
  std::ofstream(bad) << "header.begin\n type = 1\nheader.end\nspline.begin\n units.len.f = -1\n";
  const auto r = Cli({"geometry", "--wheel", bad});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("line 5: units.len.f must be positive"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(CliGeometry, ErrorsExitTwoWithOneLine) {
  TempDir dir;
  const auto bad = (dir.path() / "bad.txt").string();
  std::ofstream(bad) << "0 0\n1 nan\n";
  for (const auto& [args, message] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"geometry", "--wheel", bad}, "line 2: 'nan' is not finite"},
           {{"geometry", "--wheel", "uic60"}, "--wheel: 'uic60' is a rail profile, not a wheel"},
           {{"geometry", "--left-rail", "s1002"}, "--left-rail: 's1002' is a wheel profile"},
           {{"geometry", "--rail", "/no/such/file"},
            "--rail: no built-in profile or file named '/no/such/file'"},
           {{"geometry", "--max-shift-m", "0"}, "--max-shift-m"},
           {{"geometry", "--flange-back-distance-m", "2"},
            "--flange-back-distance-m: must be positive and below the rail gauge (got 2)"},
           {{"geometry", "--smooth-mm", "60"}, "--smooth-mm: must be in [0, 50] mm"},
           {{"geometry", "--format", "xml"}, "--format"},
           {{"profiles", "show", "nope"}, "no built-in profile or file named 'nope'"}}) {
    const auto r = Cli(args);
    EXPECT_EQ(r.exit_code, 2) << message;
    EXPECT_THAT(r.err, HasSubstr(message));
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

}  // namespace
}  // namespace wheelwear::testing
