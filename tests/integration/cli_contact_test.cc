// `wheelwear contact` through the real binary: JSON keys and values, the map, every error path.
#include <cmath>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/integration/process.h"

namespace wheelwear::testing {
namespace {

using ::testing::HasSubstr;

CommandResult Contact(std::vector<std::string> args) {
  args.insert(args.begin(), {WHEELWEAR_BINARY, "contact"});
  return RunCommand(args);
}

// Near the linear regime: a circle of 5 mm, xi = 1e-6, G = 80 GPa, nu = 0.25, and `extra`.
CommandResult LinearCase(const std::vector<std::string>& extra) {
  std::vector<std::string> args = {"--normal-force-n",
                                   "50000",
                                   "--mu",
                                   "0.3",
                                   "--creep-x",
                                   "1e-6",
                                   "--shear-modulus-pa",
                                   "80e9",
                                   "--poisson",
                                   "0.25",
                                   "--a-m",
                                   "0.005",
                                   "--b-m",
                                   "0.005",
                                   "--json"};
  args.insert(args.end(), extra.begin(), extra.end());
  return Contact(args);
}

// At small creepage the CLI reproduces Kalker's linear theory, Fx = -G a b C11 xi, with C11 for
// a/b = 1, nu = 0.25 from Kalker's Table E.3: 4.12 (docs/references.md section 1).
TEST(CliContact, JsonCarriesTheDocumentedKeysAndLinearTheory) {
  const double g = 80e9, a = 5e-3, b = 5e-3, xi = 1e-6;
  const auto r = LinearCase({"--grid", "60x60"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key :
       {"fx_n", "fy_n", "mz_n_m", "a_m", "b_m", "p0_pa", "work_global_n", "work_local_n", "k_hat",
        "slip_area_fraction", "creep_force_model", "strips"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["creep_force_model"], "fastsim-exact");  // the default
  EXPECT_NEAR(j["fx_n"].get<double>() / (-g * a * b * 4.12 * xi), 1.0, 0.02);
  EXPECT_EQ(j["strips"].size(), 60u);
  double strips = 0;
  for (const auto& s : j["strips"]) {
    ASSERT_TRUE(s.contains("y_m"));
    strips += s["work_n"].get<double>();
  }
  EXPECT_NEAR(strips, j["work_global_n"].get<double>(), 1e-9 * j["work_global_n"].get<double>());
  // p0 of an elliptic patch: 3 N / (2 pi a b).
  EXPECT_NEAR(j["p0_pa"].get<double>(), 3 * 50000 / (2 * M_PI * a * b), 1e-3);
}

// Full slip gives mu N (Coulomb), from Hertz data: a wheel of 0.42 m on a rail head of 0.3 m.
TEST(CliContact, HertzDataAndSaturation) {
  const auto r = Contact({"--normal-force-n", "60000", "--mu", "0.4", "--creep-y", "0.05",
                          "--rolling-radius-m", "0.42", "--wheel-transverse-radius-m", "inf",
                          "--rail-transverse-radius-m", "0.3", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(std::hypot(j["fx_n"].get<double>(), j["fy_n"].get<double>()) / (0.4 * 60000), 1.0,
              0.01);
  EXPECT_NEAR(j["slip_area_fraction"].get<double>(), 1.0, 0.05);
  EXPECT_GT(j["a_m"].get<double>(), 0.0);
}

TEST(CliContact, TableIsReadable) {
  const auto r = Contact(
      {"--normal-force-n", "50000", "--creep-x", "1e-3", "--a-m", "0.006", "--b-m", "0.004"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("creep forces   Fx = "));
  EXPECT_THAT(r.out, HasSubstr("K-hat"));
  EXPECT_THAT(r.out, HasSubstr("creep model    FASTSIM, its forces and moment corrected"));
  EXPECT_EQ(r.out.find('\x1b'), std::string::npos);  // no control characters
}

// The map is an SVG file that parses as XML and carries the strip series.
TEST(CliContact, MapIsAnSvgThatParses) {
  TempDir dir;
  const auto svg = (dir.path() / "map.svg").string();
  const auto r = Contact({"--normal-force-n", "44482", "--mu", "0.6", "--creep-x", "0.0019",
                          "--creep-y", "0.0011", "--spin-per-m", "0.4724", "--a-m", "0.008",
                          "--b-m", "0.004", "--map", svg});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto check = SvgOutline(svg);
  ASSERT_EQ(check.exit_code, 0) << check.err;
  EXPECT_THAT(check.out, HasSubstr("strip work (K-hat applied)"));
  EXPECT_THAT(check.out, HasSubstr("patch edge"));
  // Two maps of 20 x 20 cells at least.
  EXPECT_GT(std::stoi(check.out), 800);
}

// On a flange the wheel's rolling curvature is cos(delta) / r (Meusnier's theorem): a patch at
// 70 deg is exactly the tread patch of a wheel of radius r / cos(70 deg), and not the patch of
// radius r. The identity is the reference; the two runs are independent evaluations.
TEST(CliContact, TheContactAngleScalesTheRollingCurvature) {
  const auto patch = [](const std::string& radius, const std::string& angle_deg) {
    const auto r =
        Contact({"--normal-force-n", "40000", "--creep-x", "0.001", "--rolling-radius-m", radius,
                 "--wheel-transverse-radius-m", "-0.05", "--rail-transverse-radius-m", "0.015",
                 "--contact-angle-deg", angle_deg, "--json"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    return std::pair{j["a_m"].get<double>(), j["b_m"].get<double>()};
  };
  const double r = 0.42;
  const auto flange = patch("0.42", "70");
  char equivalent[32];
  std::snprintf(equivalent, sizeof equivalent, "%.17g", r / std::cos(70.0 * M_PI / 180.0));
  const auto same = patch(equivalent, "0");
  EXPECT_NEAR(flange.first, same.first, 1e-9 * same.first);
  EXPECT_NEAR(flange.second, same.second, 1e-9 * same.second);
  const auto tread = patch("0.42", "0");
  EXPECT_GT(std::abs(flange.first - tread.first), 0.01 * tread.first);
}

// Beside FASTSIM, `--exact` solves Kalker's exact theory on the same patch: near the linear
// regime it gives Kalker's C11 (Table E.3, a/b = 1, nu = 0.25: 4.12, as above) within 2 %, and
// FASTSIM's force error against it is small there.
TEST(CliContact, ExactTheoryBesideFastsim) {
  const double g = 80e9, a = 5e-3, b = 5e-3, xi = 1e-6;
  const auto r = LinearCase({"--exact", "12"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("exact"));
  const auto& x = j["exact"];
  for (const char* key : {"fx_n", "fy_n", "mz_n_m", "work_global_n", "slip_area_fraction",
                          "elements_across", "refinement", "fastsim_force_error"}) {
    EXPECT_TRUE(x.contains(key)) << key;
  }
  EXPECT_NEAR(x["fx_n"].get<double>() / (-g * a * b * 4.12 * xi), 1.0, 0.02);
  EXPECT_LT(x["fastsim_force_error"].get<double>(), 0.01);
  EXPECT_EQ(x["elements_across"].get<int>(), 12);
  // The table carries it too.
  const auto t = Contact({"--normal-force-n", "50000", "--creep-x", "1e-3", "--a-m", "0.005",
                          "--b-m", "0.005", "--exact", "8"});
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_THAT(t.out, HasSubstr("exact theory"));
}

// Lateral creepage against spin, where FASTSIM is worst (docs/model.md, "FASTSIM against the
// exact theory": a/b = 1, eta and phi at half their saturating values, opposed): the default
// creep model, corrected to the exact theory, comes within 0.02 mu N of the exact solution
// `--exact` makes beside it (measured 0.003); `--creep-model fastsim` is FASTSIM as the thesis
// ran it, twice the exact lateral force (0.10 mu N off).
TEST(CliContact, TheCreepModelCorrectsFastsimToTheExactTheory) {
  auto error = [](const std::string& model) {
    const auto r = Contact({"--normal-force-n",
                            "80000",
                            "--mu",
                            "0.3",
                            "--a-m",
                            "0.006",
                            "--b-m",
                            "0.006",
                            "--shear-modulus-pa",
                            "8.2e10",
                            "--poisson",
                            "0.28",
                            "--creep-y",
                            "0.0034",
                            "--spin-per-m",
                            "-1.35",
                            "--creep-model",
                            model,
                            "--exact",
                            "12",
                            "--json"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(r.out)["exact"]["fastsim_force_error"].get<double>();
  };
  EXPECT_LT(error("exact"), 0.02);
  EXPECT_GT(error("fastsim"), 0.05);
}

struct BadCase {
  std::vector<std::string> args;
  std::string message;
};
void PrintTo(const BadCase& c, std::ostream* os) { *os << "expecting \"" << c.message << "\""; }

class CliContactErrors : public ::testing::TestWithParam<BadCase> {};

// Every bad input exits 2 with one readable line that names the field.
TEST_P(CliContactErrors, ExitTwoWithOneLineNamingTheField) {
  const auto r = Contact(GetParam().args);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.err, HasSubstr(GetParam().message));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("wheelwear: ", 0), 0u) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CliContactErrors,
    ::testing::Values(
        BadCase{{"--normal-force-n", "-5", "--a-m", "0.005", "--b-m", "0.005"}, "normal_force_n"},
        BadCase{{"--normal-force-n", "5000", "--mu", "0", "--a-m", "0.005", "--b-m", "0.005"},
                "friction_coefficient"},
        BadCase{{"--normal-force-n", "5000", "--a-m", "0.005"}, "b_m: missing"},
        BadCase{{"--normal-force-n", "5000"}, "patch: give a_m and b_m"},
        BadCase{{"--normal-force-n", "5000", "--rolling-radius-m", "0.42",
                 "--wheel-transverse-radius-m", "inf", "--rail-transverse-radius-m", "0.3",
                 "--contact-angle-deg", "90"},
                "--contact-angle-deg: must be within +/-85.9 deg"},
        BadCase{{"--normal-force-n", "5000", "--a-m", "0.005", "--b-m", "0.005", "--grid", "20"},
                "--grid"},
        BadCase{{"--normal-force-n", "5000", "--a-m", "0.005", "--b-m", "0.005", "--exact", "1"},
                "exact_elements_across: must be 0 or 2-100"},
        BadCase{{"--normal-force-n", "5000", "--a-m", "0.01", "--b-m", "0.0005", "--exact", "30"},
                "exact_elements_across: 30 elements across this patch"},
        BadCase{
            {"--normal-force-n", "5000", "--a-m", "0.005", "--b-m", "0.005", "--grid", "5000x5"},
            "grid_nx"},
        BadCase{
            {"--normal-force-n", "5000", "--a-m", "0.005", "--b-m", "0.005", "--poisson", "0.7"},
            "poisson_ratio"},
        BadCase{{"--normal-force-n", "5000", "--a-m", "0.005", "--b-m", "0.005", "--bound", "box"},
                "--bound"},
        BadCase{{"--normal-force-n", "5000", "--a-m", "0.005", "--b-m", "0.005", "--creep-model",
                 "polach"},
                "--creep-model"},
        BadCase{{"--normal-force-n", "5000", "--rolling-radius-m", "0.42",
                 "--wheel-transverse-radius-m", "-0.2", "--rail-transverse-radius-m", "0.3"},
                "conformal or concave contact"},
        BadCase{{"--normal-force-n", "abc", "--a-m", "0.005", "--b-m", "0.005"},
                "--normal-force-n"}));

}  // namespace
}  // namespace wheelwear::testing
