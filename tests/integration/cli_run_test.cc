// wheelwear run through the real binary: the dynamics-only thesis case, its outputs' structure,
// and the validation of case files.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/integration/process.h"

namespace wheelwear::testing {
namespace {

using ::testing::HasSubstr;

const std::string kExamples = std::string(WHEELWEAR_SOURCE_DIR) + "/examples/thesis/";

CommandResult Cli(std::vector<std::string> args) {
  args.insert(args.begin(), WHEELWEAR_BINARY);
  return RunCommand(args, std::chrono::seconds(120));
}

// The thesis' dynamics-only case at 45 mph (section 3.6): it completes, the history has the
// documented columns with units, one row per 10 ms, and the summary the documented keys; the
// lateral displacements stay well inside the +/-15 mm table. The clearance to the flange is a
// regression check of two calibrations, not a validation: the flange onset at 7.36 mm is the AAR
// 1:20 crest fitted to the thesis' 0.29 in, and the clearance holds on the track roughness read
// as ALIGNMENT_SCALE_THESIS_RUNS, the reading of (3.19) fitted to the thesis' runs
// (docs/model.md, "Track").
TEST(CliRun, DynamicsOnlyCaseWritesItsOutputsAndKeepsItsCalibratedClearance) {
  TempDir dir;
  const auto r = Cli(
      {"run", kExamples + "dynamics-45mph-empty.json", "--no-wear", "--out", dir.path().string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos);  // no control characters off a terminal
  std::istringstream csv(Slurp(dir.path() / "history.csv"));
  std::string header;
  std::getline(csv, header);
  for (const char* col : {"t_s", "y_front_m", "y_rear_m", "alignment_front_m", "alignment_rear_m",
                          "truck_yaw_rad", "LF_normal_force_n", "RR_creep_y"}) {
    EXPECT_THAT(header, HasSubstr(col));
  }
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 1001);  // 0 to 10 s every 10 ms
  const auto s = nlohmann::json::parse(Slurp(dir.path() / "summary.json"));
  EXPECT_EQ(s["status"], "completed");
  EXPECT_NEAR(s["simulated_time_s"].get<double>(), 10.0, 1e-9);
  const double front = s["dynamics"]["max_abs_lateral_m"]["front"].get<double>();
  const double rear = s["dynamics"]["max_abs_lateral_m"]["rear"].get<double>();
  EXPECT_GT(front, 1e-3);  // the truck does respond to the alignment
  // Calibration regression: clear of the flange, whose contact starts at 7.36 mm (0.29 in).
  EXPECT_LT(front, 7.36e-3 - 2e-3);
  EXPECT_LT(rear, 7.36e-3 - 2e-3);
  EXPECT_EQ(s["dynamics"]["flange_contact_time_fraction"]["front"].get<double>(), 0.0);
  EXPECT_EQ(s["dynamics"]["flange_contact_time_fraction"]["rear"].get<double>(), 0.0);
  const auto svg = Slurp(dir.path() / "lateral.svg");
  EXPECT_THAT(svg, HasSubstr("data-name=\"front wheelset\""));
  EXPECT_THAT(svg, HasSubstr("data-name=\"rail alignment, front wheelset\""));
}

// A run that leaves the geometry (a flange climb) stops with its reason, keeps its outputs and
// exits 1.
TEST(CliRun, AStoppedRunKeepsItsOutputsAndSaysWhy) {
  TempDir dir;
  const auto case_file = dir.path() / "rough.json";
  std::ofstream(case_file)
      << R"({"wheel_profile":{"name":"aar-1in20"},"rail_profile":{"name":"rail-132re"},
             "track":{"fra_class":4,"amplitude_multiplier":3,"seed":"2"},
             "speed_m_per_s":35.7632,"simulated_time_s":6,"dynamics_only":true})";
  const auto r = Cli({"run", case_file.string(), "--out", (dir.path() / "out").string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("run stopped: "));
  const auto s = nlohmann::json::parse(Slurp(dir.path() / "out" / "summary.json"));
  EXPECT_EQ(s["status"], "stopped");
  EXPECT_THAT(s["reason"].get<std::string>(), HasSubstr("left its contact table"));
  EXPECT_LT(s["simulated_time_s"].get<double>(), 6.0);
}

// A wear run (the thesis' 45 mph AAR empty tread case, cut to 1.5 s): the summary's wheels with
// their wear figures, every profile as a file in the import format, the plots.
TEST(CliRun, WearRunWritesWheelsProfilesAndPlots) {
  TempDir dir;
  std::ifstream in(kExamples + "45mph-aar-empty-T.json");
  std::stringstream text;
  text << in.rdbuf();
  auto spec = nlohmann::json::parse(text.str());
  spec["simulated_time_s"] = 1.5;
  spec["geometry_refresh_interval_s"] = 0;  // rebuilt after every change, as the thesis does
  // The front right wheel an S1002 from its SIMPACK file: a wear grid of its own.
  std::filesystem::copy_file(
      std::string(WHEELWEAR_SOURCE_DIR) + "/tests/data/profiles/S1002_v3.prw",
      dir.path() / "rf.prw");
  spec["wheel_profiles"]["rf"]["name"] = "rf.prw";
  const auto case_file = dir.path() / "short.json";
  std::ofstream(case_file) << spec.dump();
  const auto out = dir.path() / "out";
  const auto r = Cli({"run", case_file.string(), "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = nlohmann::json::parse(Slurp(out / "summary.json"));
  EXPECT_EQ(s["status"], "completed");
  EXPECT_NEAR(s["distance_m"].get<double>(), 1.5 * 20.1168, 1e-6);
  EXPECT_EQ(s["case"]["geometry_refresh_interval_s"].get<double>(), 0.0);
  EXPECT_EQ(s["case"]["creep_force_model"], "fastsim");  // the thesis preset's
  int changes = 0;
  for (const char* w : {"LF", "RF", "LR", "RR"}) {
    ASSERT_TRUE(s["wheels"].contains(w)) << w;
    const auto& x = s["wheels"][w];
    for (const char* k :
         {"relative_wear_rate", "wear_rate_m3_per_m", "profile_changes", "volume_m3", "work_j"}) {
      EXPECT_TRUE(x.contains(k)) << w << "." << k;
    }
    EXPECT_GT(x["volume_m3"].get<double>(), 0.0) << w;
    // Rate per distance run (4.33): the volume over the distance.
    EXPECT_NEAR(x["wear_rate_m3_per_m"].get<double>(),
                x["volume_m3"].get<double>() / s["distance_m"].get<double>(), 1e-18);
    changes += x["profile_changes"].get<int>();
    // The new profile and every changed one, importable again.
    const int n = x["profile_changes"].get<int>();
    char last[64];
    std::snprintf(last, sizeof last, "%s_%04d.txt", w, n);
    EXPECT_TRUE(std::filesystem::exists(out / "profiles" / last)) << last;
    char next[64];
    std::snprintf(next, sizeof next, "%s_%04d.txt", w, n + 1);
    EXPECT_FALSE(std::filesystem::exists(out / "profiles" / next)) << next;
    // Each wheel gauged on its own new profile: the AAR flange 1 in high, the S1002's 28 mm
    // (EN 13715's nominal), and no hollow; worn on its tread in a band (a hollow of some
    // micrometres), the tip untouched, the flange no lower.
    ASSERT_TRUE(x.contains("measures") && x.contains("new_measures")) << w;
    EXPECT_NEAR(x["new_measures"]["sh_m"].get<double>(), std::string(w) == "RF" ? 0.028 : 0.0254,
                0.1e-3)
        << w;
    EXPECT_LT(x["new_measures"]["hollow_m"].get<double>(), 1e-9) << w;
    EXPECT_GE(x["measures"]["sh_m"].get<double>(), x["new_measures"]["sh_m"].get<double>() - 1e-9);
    if (n > 0) {
      EXPECT_GT(x["measures"]["hollow_m"].get<double>(), 1e-6) << w;
    }
    for (const char* k : {"sh_m", "sd_m", "qr_m", "hollow_m", "vertical_flange_m"}) {
      EXPECT_TRUE(x["measures"].contains(k)) << w << ".measures." << k;
    }
    EXPECT_EQ(x["new_measures"]["vertical_flange_m"].get<double>(), 0.0) << w;  // 70 deg flanks
  }
  EXPECT_GT(changes, 0);
  EXPECT_EQ(s["case"]["wheel_profiles"]["RF"], "rf.prw");
  // wear_depth.csv: each wheel's rows along its own grid, whose largest depth per law is the
  // summary's.
  std::istringstream depth(Slurp(out / "wear_depth.csv"));
  std::string line;
  std::getline(depth, line);
  EXPECT_EQ(line, "wheel,y_m,work_mm_per_10000km,archard_mm_per_10000km,usfd_mm_per_10000km");
  std::map<std::string, std::vector<std::vector<double>>> rows;
  while (std::getline(depth, line)) {
    std::istringstream cells(line);
    std::string wheel, cell;
    std::getline(cells, wheel, ',');
    std::vector<double> v;
    while (std::getline(cells, cell, ',')) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 4u) << line;
    rows[wheel].push_back(v);
  }
  ASSERT_EQ(rows.size(), 4u);
  for (const auto& [wheel, along] : rows) {
    SCOPED_TRACE(wheel);
    for (size_t i = 1; i < along.size(); ++i) ASSERT_GT(along[i][0], along[i - 1][0]);
    const char* laws[] = {"work", "archard", "usfd"};
    for (size_t k = 0; k < 3; ++k) {
      double top = 0;
      for (const auto& v : along) top = std::max(top, v[k + 1]);
      const double summary =
          s["wheels"][wheel]["laws"][laws[k]]["max_depth_mm_per_10000km"].get<double>();
      EXPECT_GT(summary, 0.0) << laws[k];
      EXPECT_NEAR(top / summary, 1.0, 1e-7) << laws[k];
    }
  }
  EXPECT_NE(rows["RF"].front()[0], rows["LF"].front()[0]);  // the S1002's own elements
  EXPECT_EQ(rows["LR"].front()[0], rows["LF"].front()[0]);
  EXPECT_THAT(Slurp(out / "profiles" / "LF_0000.txt"), HasSubstr("# wheelwear profile: LF-0"));
  const auto svg = Slurp(out / "consecutive.svg");
  EXPECT_THAT(svg, HasSubstr("worn depth magnified"));
  EXPECT_THAT(Slurp(out / "profiles.svg"), HasSubstr("data-name=\"worn\""));
}

// A case on a route file: it runs the route to its end; the history has the route's columns
// and the summary one entry per segment, with the documented keys, whose wear adds up to the
// wheels'.
TEST(CliRun, RouteCaseRunsTheRouteAndReportsItsSegments) {
  TempDir dir;
  std::ofstream(dir.path() / "line.json")
      << R"({"name":"test line","segments":[{"length_m":30},)"
         R"({"length_m":50,"radius_m":400,"direction":"CURVE_DIRECTION_RIGHT","cant_m":0.05,)"
         R"("transition_m":25,"speed_m_per_s":15,"flange_friction":0.2,"gauge_widening_m":0.01}]})";
  {
    std::ofstream rec(dir.path() / "rec.csv");
    rec << "# a recording car's file\ndistance_m,lateral_mm\n";
    for (int i = 0; i <= 200; ++i) rec << 0.5 * i << "," << 2 * std::sin(0.5 * i / 5) << "\n";
  }
  {
    // The same line recorded with its gauge and cant (a right curve raises the left rail).
    std::ofstream rec(dir.path() / "rec-gauge.csv");
    rec << "distance_m,lateral_mm,gauge_mm,cant_mm\n";
    for (int i = 0; i <= 200; ++i) {
      const double s = 0.5 * i, ramp = std::clamp((s - 30) / 25, 0.0, 1.0);
      rec << s << "," << 2 * std::sin(s / 5) << "," << 1435.1 + 10 * ramp << "," << -50 * ramp
          << "\n";
    }
  }
  std::ofstream(dir.path() / "case.json")
      << R"({"wheel_profile":{"name":"aar-1in20"},"rail_profile":{"name":"rail-132re"},)"
         R"("track":{"measured":{"file":"rec.csv"}},"speed_m_per_s":20,)"
         R"("route":{"file":"line.json"},"wear":{"scale_factor":0.003}})";
  const auto out = dir.path() / "out";
  const auto r = Cli({"run", (dir.path() / "case.json").string(), "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = nlohmann::json::parse(Slurp(out / "summary.json"));
  EXPECT_NEAR(s["distance_m"].get<double>(), 80.0, 0.1);
  EXPECT_EQ(s["case"]["route"], "test line");
  EXPECT_EQ(s["case"]["creep_force_model"], "fastsim-exact");  // a case's default
  ASSERT_EQ(s["segments"].size(), 2u);
  const auto& curve = s["segments"][1];
  EXPECT_EQ(curve["direction"], "right");
  EXPECT_EQ(curve["radius_m"], 400.0);
  EXPECT_EQ(curve["start_m"], 30.0);
  EXPECT_EQ(curve["end_m"], 80.0);
  double volume = 0;
  for (const auto& g : s["segments"]) volume += g["volume_m3"]["LF"].get<double>();
  EXPECT_NEAR(volume, s["wheels"]["LF"]["volume_m3"].get<double>(),
              1e-9 * s["wheels"]["LF"]["volume_m3"].get<double>());
  for (const char* key : {"flange_contact_time_fraction", "mean_angle_of_attack_rad",
                          "max_abs_angle_of_attack_rad", "time_s"}) {
    EXPECT_TRUE(curve.contains(key)) << key;
  }
  std::istringstream csv(Slurp(out / "history.csv"));
  std::string header;
  std::getline(csv, header);
  for (const char* col : {"distance_m", "curvature_per_m", "cant_m", "angle_of_attack_front_rad",
                          "angle_of_attack_rear_rad"}) {
    EXPECT_THAT(header, HasSubstr(col));
  }
  // The measured alignment is the one the wheelsets ran on (its 2 mm sine, after the run-in).
  EXPECT_GT(s["dynamics"]["max_abs_lateral_m"]["front"].get<double>(), 1e-4);

  // Recorded with the route's own widening and cant, the line runs as the route does (the
  // record's linear ramps sampled every 0.5 m are the route's; the widening's ramp meets the
  // record's gauges at 2 mm steps, the route's at its two ends: GaugeTables). Without wear,
  // whose profile updates, each a threshold, magnify any difference.
  auto dynamics = [&](const std::string& name, const std::string& record) {
    std::ofstream(dir.path() / (name + ".json"))
        << R"({"wheel_profile":{"name":"aar-1in20"},"rail_profile":{"name":"rail-132re"},)"
           R"("track":{"measured":{"file":")"
        << record << R"("}},"speed_m_per_s":20,"route":{"file":"line.json"},"dynamics_only":true})";
    const auto o = dir.path() / ("out-" + name);
    const auto run = Cli({"run", (dir.path() / (name + ".json")).string(), "--out", o.string()});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return nlohmann::json::parse(Slurp(o / "summary.json"));
  };
  const auto routed = dynamics("routed", "rec.csv"),
             recorded = dynamics("recorded", "rec-gauge.csv");
  const double y_routed = routed["dynamics"]["max_abs_lateral_m"]["front"].get<double>();
  EXPECT_NEAR(recorded["dynamics"]["max_abs_lateral_m"]["front"].get<double>(), y_routed,
              1e-3 * y_routed);
  const double aoa = routed["segments"][1]["mean_angle_of_attack_rad"]["front"].get<double>();
  EXPECT_NEAR(recorded["segments"][1]["mean_angle_of_attack_rad"]["front"].get<double>(), aoa,
              0.02 * std::abs(aoa));
}

// The life example, shortened: its steps in summary.json's `life` (issue 19's keys) and
// life.csv, each wheel's km to its limit (a 0.02 mm hollow), the profiles of every step and the
// measures' plot.
TEST(CliRun, LifeCaseWritesItsStepsAndTheKmToTheLimits) {
  TempDir dir;
  auto spec = ShortLifeCase();
  spec["life"]["samples"] = 2;  // and the P10-P90 band
  const auto case_file = dir.path() / "life.json";
  std::ofstream(case_file) << spec.dump();
  const auto out = dir.path() / "out";
  const auto r = Cli({"run", case_file.string(), "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = nlohmann::json::parse(Slurp(out / "summary.json"));
  EXPECT_EQ(s["status"], "completed");
  const auto& life = s["life"];
  ASSERT_GE(life["steps"].size(), 2u);
  EXPECT_EQ(life["steps"][0]["distance_km"], 0.0);
  const auto& last = life["steps"].back();
  for (const char* w : {"LF", "RF", "LR", "RR"}) {
    for (const char* key : {"sh_m", "sd_m", "qr_m", "hollow_m", "vertical_flange_m", "volume_m3"}) {
      EXPECT_TRUE(last["wheels"][w].contains(key)) << w << " " << key;
    }
    EXPECT_GT(last["wheels"][w]["volume_m3"].get<double>(), 0.0) << w;
    EXPECT_LE(last["wheels"][w]["p10"]["sd_m"].get<double>(),
              last["wheels"][w]["p90"]["sd_m"].get<double>())
        << w;
    const auto& k = life["km_to_limit"][w];
    // Every wheel's tread hollows by 0.02 mm well within 20,000 km, in every sample.
    ASSERT_TRUE(k["p50"].is_number()) << w;
    EXPECT_EQ(k["governing"], "hollow");
    EXPECT_LE(k["p10"].get<double>(), k["p50"].get<double>());
    EXPECT_LE(k["p50"].get<double>(), k["p90"].get<double>());
    EXPECT_GT(k["p10"].get<double>(), 0.0);
    EXPECT_LT(k["p90"].get<double>(), 20000.0);
  }
  EXPECT_TRUE(std::filesystem::exists(out / "life.csv"));
  const auto plot = SvgOutline(out / "measures.svg");  // the nominal lines and the band
  ASSERT_EQ(plot.exit_code, 0) << plot.err;
  EXPECT_THAT(plot.out, HasSubstr("RF;RF P10;RF P90"));
  EXPECT_TRUE(std::filesystem::exists(out / "profiles" / "RF_0001.txt"));
  EXPECT_THAT(r.out, HasSubstr("(hollow)"));
  // The run above took every core (the case sets no threads); on one thread the files are the
  // same byte for byte.
  const auto one = dir.path() / "one";
  const auto r1 = Cli({"run", case_file.string(), "--out", one.string(), "--threads", "1"});
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  for (const char* file : {"summary.json", "life.csv", "profiles/RF_0001.txt"}) {
    EXPECT_EQ(Slurp(one / file), Slurp(out / file)) << file;
  }
  const auto bad = Cli({"run", case_file.string(), "--out", one.string(), "--threads", "0"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--threads"));
}

TEST(CliRun, BadCasesExitTwoNamingTheField) {
  TempDir dir;
  const std::string base =
      R"("wheel_profile":{"name":"aar-1in20"},"rail_profile":{"name":"rail-132re"})";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{" + base + R"(,"speed_m_per_s":-3})", "speed_m_per_s: must be in [1, 100]"},
      // Positive, but its substeps would never end (a case at 1e-9 m/s ran without end before).
      {"{" + base + R"(,"speed_m_per_s":1e-9})", "speed_m_per_s: must be in [1, 100]"},
      {"{" + base + R"(,"speed_m_per_s":20,"track":{"fra_class":7}})", "track.fra_class"},
      {"{" + base + R"(,"speed_m_per_s":20,"track":{"alignment_scale":7}})",
       "track.alignment_scale: is not a known scale (got 7)"},
      {"{" + base + R"(,"speed_m_per_s":20,"time_step_s":0.1})", "time_step_s"},
      {"{" + base + R"(,"speed_m_per_s":20,"geometry_refresh_interval_s":-1})",
       "geometry_refresh_interval_s: must be between 0 and simulated_time_s (got -1)"},
      {"{" + base + R"(,"speed_m_per_s":20,"speed":3})", "case file:"},
      {R"({"wheel_profile":{"name":"nope"},"rail_profile":{"name":"rail-132re"},"speed_m_per_s":20})",
       "wheel_profile.name: no profile named 'nope'"},
      {R"({"wheel_profile":{"name":"uic60"},"rail_profile":{"name":"rail-132re"},"speed_m_per_s":20})",
       "is a rail profile, not a wheel"},
      {"{" + base + R"(,"speed_m_per_s":20,"wear":{"scale_factor":-1}})", "wear.scale_factor"},
      {"{" + base +
           R"(,"speed_m_per_s":20,"route":{"segments":[{"length_m":50,"radius_m":20,)"
           R"("direction":"CURVE_DIRECTION_LEFT"}]}})",
       "route.segments[0].radius_m: must be 0 (tangent) or 50 m to 1e6 m (got 20)"},
      {"{" + base + R"(,"speed_m_per_s":20,"route":{"file":"missing.json"}})",
       "route.file: cannot read"},
      {"{" + base +
           R"(,"speed_m_per_s":20,"simulated_time_s":100,)"
           R"("route":{"segments":[{"length_m":100}]}})",
       "simulated_time_s: must be at most the route's running time (got 100)"},
      {"{" + base + R"(,"speed_m_per_s":20,"track":{"measured":{"file":"none.csv"}}})",
       "track.measured.file: cannot read"},
      {"{" + base +
           R"(,"speed_m_per_s":20,"track":{"measured":{"csv":"distance_m,lateral_mm\n0,0\n0,1\n"}}})",
       "track.measured: line 3: distance_m: does not increase (got 0)"},
      {"{" + base +
           R"(,"speed_m_per_s":20,"track":{"measured":{"csv":"distance_m,lateral_mm\n0,0\n1,1\n"}}})",
       "track.measured: ends before the run does, at 200 m (got 1)"},
      {"{" + base +
           R"(,"speed_m_per_s":20,"simulated_time_s":1,"track":{"measured":{"csv":)"
           R"("distance_m,lateral_mm,gauge_mm\n0,0,1435.1\n5,0,1475\n10,0,1435.1\n15,0,1435\n20,0,1435\n25,0,1435\n"}}})",
       "track.measured: the gauge at 5 m is 39.9 mm wide of track_geometry.rail_gauge_m 1.4351 m; "
       "at most 12.7 mm tight or 38.1 mm wide (49 CFR 213.53) (got 1.475)"},
      {"{" + base +
           R"(,"speed_m_per_s":20,"route":{"segments":[{"length_m":500,"radius_m":300,)"
           R"("direction":"CURVE_DIRECTION_LEFT","gauge_widening_m":0.1}]}})",
       "route.segments[0].gauge_widening_m: must be 0 to 0.035 m (got 0.1)"},
      {"{" + base + R"(,"speed_m_per_s":20,"wear":{"physical":{}},"life":{"wear_step_m":1}})",
       "life.wear_step_m: must be between 1e-6 and 2e-3 m (got 1)"},
      {"{" + base + R"(,"speed_m_per_s":20,"life":{"target_distance_km":1000}})",
       "life: needs a physical wear law"},
      {"{" + base +
           R"(,"speed_m_per_s":20,"wear":{"physical":{}},"life":{"limits":{"sh_max_m":0,)"
           R"("sd_min_m":0,"hollow_max_m":0,"vertical_flange_max_m":0}}})",
       "life.limits: must set at least one limit"},
      {"{" + base + R"(,"speed_m_per_s":20,"wear":{"driving_law":9}})",
       "wear.driving_law: is not a known law"},
      {"not json", "case file:"}};
  int k = 0;
  for (const auto& [text, message] : cases) {
    // Not "c" + std::to_string(...): GCC 12 at -O3 reports a bogus -Wrestrict for a one-character
    // literal prepended to a temporary string (GCC bug 105329).
    const auto file = dir.path() / ("case-" + std::to_string(k++) + ".json");
    std::ofstream(file) << text;
    const auto r = Cli({"run", file.string(), "--out", (dir.path() / "o").string()});
    EXPECT_EQ(r.exit_code, 2) << text;
    EXPECT_THAT(r.err, HasSubstr(message)) << text;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

}  // namespace
}  // namespace wheelwear::testing
