// A life case's operating cases (docs/cases.md, "Life cases"): each is the life's case with its
// load, speed or friction changed, converted as any case (its load's defaults included), and its
// errors are named under its place in the list.
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "jobspec/jobspec.h"

namespace wheelwear::jobspec {
namespace {

using ::testing::HasSubstr;

wheelwear::v1::JobSpec TangentLife() {
  std::ifstream in(std::string(WHEELWEAR_SOURCE_DIR) + "/examples/life/aar-1in20-tangent.json");
  std::stringstream text;
  text << in.rdbuf();
  wheelwear::v1::JobSpec spec;
  EXPECT_EQ(ParseCaseJson(text.str(), &spec), std::nullopt);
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

TEST(LifeSpec, AnOperatingCasesErrorNamesItsPlace) {
  wheelwear::v1::JobSpec spec = TangentLife();
  spec.mutable_life()->add_operating_cases()->set_share(1);
  auto* fast = spec.mutable_life()->add_operating_cases();
  fast->set_share(1);
  fast->set_speed_m_per_s(120);
  simulation::Case c;
  auto error = ToCase(spec, BuiltinProfiles(), &c);
  ASSERT_TRUE(error.has_value());
  EXPECT_THAT(*error, HasSubstr("life.operating_cases[1].speed_m_per_s: must be in (0, 100] m/s"));

  fast->clear_speed_m_per_s();
  fast->set_share(-2);
  error = ToCase(spec, BuiltinProfiles(), &c);
  ASSERT_TRUE(error.has_value());
  EXPECT_THAT(*error, HasSubstr("life.operating_cases[1].share: must be positive"));
}

}  // namespace
}  // namespace wheelwear::jobspec
