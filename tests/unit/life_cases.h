// The short lives the life tests run (sim/simulation/life.h): tangent track, the AAR wheel.
#pragma once

#include <gtest/gtest.h>

#include "sim/profile/builtin.h"
#include "sim/simulation/life.h"

namespace wheelwear::simulation {

inline Case TangentCase(double seconds) {
  Case c;
  c.wheel = *profile::BuiltinProfile("aar-1in20");
  c.rail = *profile::BuiltinProfile("rail-132re");
  c.vehicle.parameters = vehicle::EmptyHopperCar();
  c.vehicle.speed_m_per_s = 20.1168;
  c.alignment.fra_class = 5;
  c.alignment.seed = 3;
  c.dynamics.simulated_time_s = seconds;
  c.dynamics_only = false;
  for (auto& m : c.measures) m = profile::GaugeSettings(c.wheel, /*aar=*/true);
  return c;
}

inline profile::WheelMeasures NewMeasures(const Case& c) {
  profile::WheelMeasures m;
  EXPECT_FALSE(profile::MeasureWheel(c.wheel, c.measures[0], &m, &c.wheel));
  return m;
}

// A short life: the flange of this truck's hunting right front wheel thins 0.1 mm in about
// 3000 km; the target stops it soon after.
inline LifeSettings ShortLife(const Case& c, double wear_step_m) {
  LifeSettings s;
  s.limits.sd_min_m = NewMeasures(c).flange_thickness_m - 0.1e-3;
  s.wear_step_m = wear_step_m;
  s.target_distance_m = 4000e3;
  return s;
}

}  // namespace wheelwear::simulation
