// A life case's operating cases (docs/cases.md, "Life cases"): each is the life's case with its
// load, speed or friction changed, converted as any case (its load's defaults included), and its
// errors are named under its place in the list.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "api/jobspec.h"

namespace wheelwear::api {
namespace {

using ::testing::HasSubstr;

const std::string kLifeExamples = std::string(WHEELWEAR_SOURCE_DIR) + "/examples/life";

wheelwear::v1::JobSpec Example(const std::string& file) {
  std::ifstream in(kLifeExamples + "/" + file);
  std::stringstream text;
  text << in.rdbuf();
  wheelwear::v1::JobSpec spec;
  EXPECT_EQ(ParseCaseJson(text.str(), &spec), std::nullopt) << file;
  return spec;
}

wheelwear::v1::JobSpec TangentLife() {
  wheelwear::v1::JobSpec spec = Example("aar-1in20-tangent.json");
  spec.clear_time_step_s();  // each load's own default
  return spec;
}

TEST(LifeSpec, EachOperatingCaseIsTheCaseWithItsChanges) {
  wheelwear::v1::JobSpec spec = TangentLife();
  auto* loaded = spec.mutable_life()->add_operating_cases();
  loaded->set_name("loaded");
  loaded->set_share(0.4);
  loaded->set_load(wheelwear::v1::VEHICLE_LOAD_FULL);
  loaded->set_speed_m_per_s(18);
  auto* wet = spec.mutable_life()->add_operating_cases();
  wet->set_share(0.6);
  wet->set_friction_coefficient(0.25);
  simulation::Case c;
  ASSERT_EQ(ToCase(spec, BuiltinProfiles(), &c), std::nullopt);
  ASSERT_TRUE(c.life.has_value());
  ASSERT_EQ(c.life->operating_cases.size(), 2u);
  const simulation::OperatingCase& a = c.life->operating_cases[0];
  const simulation::OperatingCase& b = c.life->operating_cases[1];
  EXPECT_EQ(a.name, "loaded");
  EXPECT_EQ(b.name, "1");  // unnamed: its place
  EXPECT_EQ(a.share, 0.4);
  // The loaded car's masses and the thesis' loaded time step; the speed given.
  EXPECT_EQ(a.c->vehicle.parameters.carbody_mass_kg, vehicle::LoadedHopperCar().carbody_mass_kg);
  EXPECT_EQ(a.c->dynamics.time_step_s, 4e-4);
  EXPECT_EQ(a.c->vehicle.speed_m_per_s, 18.0);
  EXPECT_EQ(a.c->vehicle.friction_coefficient, c.vehicle.friction_coefficient);
  // The other keeps the case's load and speed, with its own friction; neither has a life.
  EXPECT_EQ(b.c->vehicle.parameters.carbody_mass_kg, c.vehicle.parameters.carbody_mass_kg);
  EXPECT_EQ(b.c->vehicle.speed_m_per_s, c.vehicle.speed_m_per_s);
  EXPECT_EQ(b.c->vehicle.friction_coefficient, 0.25);
  EXPECT_FALSE(a.c->life.has_value());
  EXPECT_EQ(a.c->wheel.y_m, c.wheel.y_m);
}

// The limits: an AAR wheel's default is the AAR's, the vertical flange's 1 in among them; a
// limit set in the case replaces its default, 0 turns it off, and the others keep theirs.
TEST(LifeSpec, TheWheelFamilysLimitsUnlessTheCaseSetsThem) {
  wheelwear::v1::JobSpec spec = TangentLife();
  spec.mutable_life()->clear_limits();
  simulation::Case c;
  ASSERT_EQ(ToCase(spec, BuiltinProfiles(), &c), std::nullopt);
  const simulation::WheelLimits aar = simulation::AarLimits();
  EXPECT_EQ(c.life->limits.vertical_flange_max_m, 0.0254);
  EXPECT_EQ(c.life->limits.sh_max_m, aar.sh_max_m);
  EXPECT_EQ(c.life->limits.qr_min_m, 0.0);
  spec.mutable_life()->mutable_limits()->set_vertical_flange_max_m(0.020);
  spec.mutable_life()->mutable_limits()->set_hollow_max_m(0);
  ASSERT_EQ(ToCase(spec, BuiltinProfiles(), &c), std::nullopt);
  EXPECT_EQ(c.life->limits.vertical_flange_max_m, 0.020);
  EXPECT_EQ(c.life->limits.hollow_max_m, 0.0);
  EXPECT_EQ(c.life->limits.sd_min_m, aar.sd_min_m);
}

// A route's curves as short representative cases: an operating case's route and running time
// replace the case's; without its own time it runs its own route's.
TEST(LifeSpec, AnOperatingCasesRouteAndTimeReplaceTheCases) {
  wheelwear::v1::JobSpec spec = TangentLife();
  auto* curve = spec.mutable_life()->add_operating_cases();
  curve->set_share(1);
  auto* seg = curve->mutable_route()->add_segments();
  seg->set_length_m(150);
  seg->set_radius_m(600);
  seg->set_direction(wheelwear::v1::CURVE_DIRECTION_LEFT);
  seg->set_transition_m(40);
  auto* short_tangent = spec.mutable_life()->add_operating_cases();
  short_tangent->set_share(3);
  short_tangent->set_simulated_time_s(1.5);
  simulation::Case c;
  ASSERT_EQ(ToCase(spec, BuiltinProfiles(), &c), std::nullopt);
  const simulation::Case& a = *c.life->operating_cases[0].c;
  const simulation::Case& b = *c.life->operating_cases[1].c;
  ASSERT_EQ(a.route.segments.size(), 1u);
  EXPECT_EQ(a.route.segments[0].radius_m, 600.0);
  // Its route's running time at the case's speed, not the case's 3 s.
  EXPECT_NEAR(a.dynamics.simulated_time_s, 150.0 / c.vehicle.speed_m_per_s, 1e-9);
  EXPECT_TRUE(b.route.segments.empty());
  EXPECT_EQ(b.dynamics.simulated_time_s, 1.5);
  EXPECT_EQ(c.dynamics.simulated_time_s, 3.0);
  // A route file beside the case is read for it, and its errors name its place.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("life_spec_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "curve.json") << R"({"segments": [{"length_m": 90, "radius_m": 800}]})";
  std::ofstream(dir / "bad.json") << R"({"segments": [{"length_m": "long"}]})";
  wheelwear::v1::JobSpec with_file = TangentLife();
  auto* from_file = with_file.mutable_life()->add_operating_cases();
  from_file->set_share(1);
  from_file->mutable_route()->set_file("curve.json");
  ASSERT_EQ(InlineCaseFiles(dir.string(), &with_file), std::nullopt);
  EXPECT_EQ(with_file.life().operating_cases(0).route().segments(0).radius_m(), 800.0);
  EXPECT_EQ(with_file.life().operating_cases(0).route().name(), "curve.json");
  from_file->mutable_route()->Clear();
  from_file->mutable_route()->set_file("bad.json");
  auto error = InlineCaseFiles(dir.string(), &with_file);
  ASSERT_TRUE(error.has_value());
  EXPECT_THAT(*error, HasSubstr("life.operating_cases[0].route.file: "));
  std::filesystem::remove_all(dir);
}

// The examples with operating cases convert, their cases as the files say.
TEST(LifeSpec, TheOperatingCaseExamplesConvert) {
  for (const auto& [file, names] : {std::pair<std::string, std::vector<std::string>>{
                                        "aar-1in20-empty-and-loaded.json", {"empty", "loaded"}},
                                    {"freight-line-aar-1in20-representative.json",
                                     {"tangent", "R2000", "R1000", "R600", "R300"}}}) {
    wheelwear::v1::JobSpec spec = Example(file);
    ASSERT_EQ(InlineCaseFiles(kLifeExamples, &spec), std::nullopt) << file;
    simulation::Case c;
    ASSERT_EQ(ToCase(spec, BuiltinProfiles(), &c), std::nullopt) << file;
    ASSERT_EQ(c.life->operating_cases.size(), names.size()) << file;
    for (size_t i = 0; i < names.size(); ++i) {
      EXPECT_EQ(c.life->operating_cases[i].name, names[i]) << file;
    }
  }
}

TEST(LifeSpec, AnOperatingCasesErrorNamesItsPlace) {
  wheelwear::v1::JobSpec spec = TangentLife();
  spec.mutable_life()->add_operating_cases()->set_share(1);
  auto* fast = spec.mutable_life()->add_operating_cases();
  fast->set_share(1);
  fast->set_speed_m_per_s(120);
  simulation::Case c;
  auto error = ToCase(spec, BuiltinProfiles(), &c);
  ASSERT_TRUE(error.has_value());
  EXPECT_THAT(*error, HasSubstr("life.operating_cases[1].speed_m_per_s: must be in [1, 100] m/s"));

  fast->clear_speed_m_per_s();
  fast->set_share(-2);
  error = ToCase(spec, BuiltinProfiles(), &c);
  ASSERT_TRUE(error.has_value());
  EXPECT_THAT(*error, HasSubstr("life.operating_cases[1].share: must be positive"));
}

}  // namespace
}  // namespace wheelwear::api
