// A case whose wheels and rails each have their own profile (measured wheels differ): the spec's
// fields resolve to the right wheel and rail, each profile lands on its own side, and the
// physics follows from it (a wheelset with a smaller wheel runs off-centre towards it, by the
// offset at which its wheels' rolling radii are equal).
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "api/jobspec.h"
#include "sim/profile/builtin.h"
#include "sim/simulation/simulation.h"
#include "tests/support/history.h"

namespace wheelwear::simulation {
namespace {

using testing::Last;

// `p` with its surface moved by dz_m (up: material off a wheel's tread; down: off a rail's head)
// over [from_m, to_m] of its own lateral coordinate, with raised-cosine ramps of ramp_m outside.
profile::Profile Worn(profile::Profile p, double from_m, double to_m, double ramp_m, double dz_m,
                      const std::string& name) {
  for (size_t i = 0; i < p.y_m.size(); ++i) {
    const double y = p.y_m[i];
    const double out = y < from_m ? from_m - y : y > to_m ? y - to_m : 0.0;
    if (out < ramp_m) p.z_m[i] += dz_m * 0.5 * (1 + std::cos(std::numbers::pi * out / ramp_m));
  }
  p.name = name;
  return p;
}

// The empty car at 20 m/s on perfect tangent track: AAR 1:20 wheels on 132 RE rails.
Case TangentCase(double seconds) {
  Case c;
  c.wheel = *profile::BuiltinProfile("aar-1in20");
  c.rail = *profile::BuiltinProfile("rail-132re");
  c.vehicle.parameters = vehicle::EmptyHopperCar();
  c.vehicle.speed_m_per_s = 20;
  c.alignment.amplitude_multiplier = 0;
  c.dynamics.simulated_time_s = seconds;
  return c;
}

// Two wheels of one wheelset whose radii differ by d: on tangent track the wheelset rolls free
// of longitudinal creep only where r_L(y) = r_R(y), about d / (2 lambda) towards the smaller
// wheel on a cone (Wickens, Fundamentals of rail vehicle dynamics, ch. 2: the wheelset's
// kinematic equilibrium). Here the right wheels of both wheelsets are 0.2 mm smaller, so the
// whole truck can take that offset without yawing; the offset is found from the contact table of
// the unequal wheelset by bisection, and the time-domain run must settle on it. The centre
// plate slips freely here (no breakout moment), as in the linear model's tests: its Coulomb
// friction would hold the truck wherever the transient leaves it (2.2-2.4 mm with it).
TEST(OwnProfiles, ASmallerRightWheelMovesTheWheelsetsToThePureRollingOffset) {
  Case c = TangentCase(12);
  c.vehicle.parameters.centreplate_breakout_n_m = 0;
  const double r0 = c.track.left_nominal_radius_m, d = 2e-4;
  c.own_radii_m[vehicle::kRightFront] = c.own_radii_m[vehicle::kRightRear] = r0 - d;
  geometry::GeometryOptions options;
  options.flange_onsets = false;
  const geometry::ContactTable table = NewWheelsetGeometry(c, 0, options).CalcTable();
  auto mismatch = [&](double y) {
    const geometry::GeometryLookup l = table.Lookup(y);
    return l.left.main().rolling_radius_m - l.right.main().rolling_radius_m;
  };
  // Centred, the radii differ by d, and a little more: the wheelset rolls by d over its
  // contact spacing, which moves both contacts along their treads.
  EXPECT_NEAR(mismatch(0) / d, 1.0, 0.1);
  double lo = -6e-3, hi = 0;  // to the right, towards the smaller wheel
  ASSERT_LT(mismatch(lo) * mismatch(hi), 0.0);
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (((mismatch(lo) < 0) == (mismatch(mid) < 0)) ? lo : hi) = mid;
  }
  const double y0 = 0.5 * (lo + hi);
  // On the 1:20 tread near its centre (lambda about 0.05): 2 mm.
  EXPECT_NEAR(y0, -d / (2 * 0.05), 0.5e-3);

  const CaseResult r = RunCase(c);
  ASSERT_TRUE(r.completed()) << r.reason;
  EXPECT_NEAR(Last(r, "y_front_m") / y0, 1.0, 0.01);
  EXPECT_NEAR(Last(r, "y_rear_m") / y0, 1.0, 0.01);
  // The same wheels on the left instead: the mirror image.
  Case m = TangentCase(12);
  m.vehicle.parameters.centreplate_breakout_n_m = 0;
  m.own_radii_m[vehicle::kLeftFront] = m.own_radii_m[vehicle::kLeftRear] = r0 - d;
  const CaseResult mr = RunCase(m);
  ASSERT_TRUE(mr.completed()) << mr.reason;
  EXPECT_NEAR(Last(mr, "y_front_m"), -Last(r, "y_front_m"), 1e-9);
  // Equal wheels: centred.
  EXPECT_NEAR(Last(RunCase(TangentCase(12)), "y_front_m"), 0.0, 1e-9);
}

// Each wheelset's geometry is made of its own wheels, left and right, on the case's rails.
TEST(OwnProfiles, EachWheelsetIsMadeOfItsOwnWheels) {
  Case c = TangentCase(1);
  const profile::Profile heumann = *profile::BuiltinProfile("heumann");
  const profile::Profile uic60 = *profile::BuiltinProfile("uic60");
  c.own_wheels[vehicle::kRightRear] = heumann;
  c.right_rail = uic60;
  c.own_radii_m[vehicle::kLeftRear] = 0.41;
  geometry::GeometryOptions options;
  options.flange_onsets = false;
  geometry::TrackSetup rear_track = c.track;
  rear_track.left_nominal_radius_m = 0.41;
  const geometry::ContactTable rear = NewWheelsetGeometry(c, 1, options).CalcTable();
  const geometry::ContactTable by_hand =
      geometry::WheelsetGeometry(c.wheel, heumann, c.rail, uic60, rear_track, options).CalcTable();
  const geometry::ContactTable front = NewWheelsetGeometry(c, 0, options).CalcTable();
  const geometry::ContactTable front_by_hand =
      geometry::WheelsetGeometry(c.wheel, c.wheel, c.rail, uic60, c.track, options).CalcTable();
  for (double y = -8e-3; y <= 8e-3; y += 1e-3) {
    for (auto [t, h] : {std::pair{&rear, &by_hand}, std::pair{&front, &front_by_hand}}) {
      const geometry::GeometryLookup a = t->Lookup(y), b = h->Lookup(y);
      EXPECT_EQ(a.roll_rad, b.roll_rad) << y;
      EXPECT_EQ(a.left.main().rolling_radius_m, b.left.main().rolling_radius_m) << y;
      EXPECT_EQ(a.right.main().contact_angle_rad, b.right.main().contact_angle_rad) << y;
    }
  }
  EXPECT_EQ(NominalRadiusM(c, vehicle::kLeftRear), 0.41);
  EXPECT_EQ(NominalRadiusM(c, vehicle::kLeftFront), c.track.left_nominal_radius_m);
}

// A right curve with the front right wheel and the right rail worn is the mirror image of a
// left curve with the front left wheel and the left rail worn, wear included: each wheel's and
// each rail's own profile lies on its own side.
TEST(OwnProfiles, AWornWheelAndRailOnOneSideMirrorToTheOther) {
  auto curve_case = [](track::CurveDirection d) {
    Case c = TangentCase(0);
    c.route.speed_m_per_s = 18;
    c.route.tread_friction = c.route.flange_friction = 0.4;
    c.vehicle.friction_coefficient = 0.4;
    c.vehicle.speed_m_per_s = 18;
    c.route.segments = {
        {.length_m = 40},
        {.length_m = 120, .radius_m = 400, .direction = d, .cant_m = 0.05, .transition_m = 60}};
    c.dynamics.simulated_time_s = track::Route(c.route).run_time_s();
    c.dynamics_only = false;
    c.wear.scale_factor = 0;
    c.wear.wear_index_m2_per_n = 1.74e-13;  // McEwen and Harvey: the profiles stay new
    c.wear.distance_amplification = 1;
    // A tread hollowed 0.3 mm on its field side, and 0.3 mm smaller.
    const profile::Profile wheel = Worn(c.wheel, 0.004, 0.02, 0.008, 3e-4, "worn-wheel");
    // The rail's gauge corner (its negative y, towards the track centre) worn 0.3 mm.
    const profile::Profile rail = Worn(c.rail, -0.035, -0.015, 0.01, -3e-4, "worn-rail");
    const bool left = d == track::CurveDirection::kLeft;
    const int worn = left ? vehicle::kLeftFront : vehicle::kRightFront;
    c.own_wheels[worn] = wheel;
    c.own_radii_m[worn] = c.track.left_nominal_radius_m - 3e-4;
    (left ? c.rail : c.right_rail) = rail;
    if (left) c.right_rail = *profile::BuiltinProfile("rail-132re");
    return c;
  };
  const Case lc = curve_case(track::CurveDirection::kLeft);
  const Case rc = curve_case(track::CurveDirection::kRight);
  EXPECT_EQ(RailOf(lc, true).name, "worn-rail");
  EXPECT_EQ(RailOf(lc, false).name, "rail-132re");
  EXPECT_EQ(RailOf(rc, true).name, "rail-132re");
  EXPECT_EQ(RailOf(rc, false).name, "worn-rail");
  const CaseResult left = RunCase(lc);
  const CaseResult right = RunCase(rc);
  ASSERT_TRUE(left.completed()) << left.reason;
  ASSERT_TRUE(right.completed()) << right.reason;
  for (const char* k : {"y_front_m", "y_rear_m", "angle_of_attack_front_rad", "truck_yaw_rad"}) {
    EXPECT_NEAR(Last(left, k), -Last(right, k), 1e-8 * std::abs(Last(left, k)) + 1e-15) << k;
  }
  EXPECT_NEAR(Last(left, "LF_normal_force_n") / Last(right, "RF_normal_force_n"), 1.0, 1e-8);
  for (auto [a, b] : {std::pair{vehicle::kLeftFront, vehicle::kRightFront},
                      std::pair{vehicle::kLeftRear, vehicle::kRightRear}}) {
    ASSERT_GT(left.wheels[a].volume_m3, 0.0);
    EXPECT_NEAR(left.wheels[a].volume_m3 / right.wheels[b].volume_m3, 1.0, 1e-8);
    EXPECT_NEAR(left.wheels[b].volume_m3 / right.wheels[a].volume_m3, 1.0, 1e-8);
  }
  // Each wheel's wear is laid on its own new profile: the worn wheel's first snapshot is it.
  for (const ProfileSnapshot& s : left.snapshots) {
    if (s.sequence != 0) continue;
    EXPECT_EQ(s.profile.z_m, NewWheel(lc, s.wheel).z_m) << s.wheel;
  }
  // And the worn side differs from the new one (the profiles were not ignored).
  const CaseResult plain = [&] {
    Case c = lc;
    for (auto& w : c.own_wheels) w = {};
    for (double& r : c.own_radii_m) r = 0;
    c.rail = c.right_rail;
    return RunCase(c);
  }();
  EXPECT_GT(std::abs(Last(left, "y_front_m") - Last(plain, "y_front_m")), 1e-5);
}

// The spec's fields: each own profile reaches its wheel, errors name the field, and the four
// wheels' own profiles equal to the case's wheel give the case's run to the bit.
TEST(OwnProfiles, TheSpecsFieldsReachTheirWheelsAndRails) {
  namespace v1 = wheelwear::v1;
  v1::JobSpec spec;
  ASSERT_EQ(api::ParseCaseJson(R"({"wheel_profile": {"name": "aar-1in20"},
      "rail_profile": {"name": "rail-132re"}, "speed_m_per_s": 20, "simulated_time_s": 0.5,
      "wheel_profiles": {"rr": {"name": "heumann"}}, "right_rail_profile": {"name": "uic60"}})",
                               &spec),
            std::nullopt);
  std::vector<std::string> fields;
  for (const auto& p : api::SpecProfiles(spec)) fields.push_back(p.field);
  EXPECT_EQ(fields, (std::vector<std::string>{"wheel_profile", "rail_profile", "wheel_profiles.rr",
                                              "right_rail_profile"}));
  Case c;
  ASSERT_EQ(api::ToCase(spec, api::BuiltinProfiles(), &c), std::nullopt);
  EXPECT_EQ(NewWheel(c, vehicle::kLeftFront).name, "aar-1in20");
  EXPECT_EQ(NewWheel(c, vehicle::kRightFront).name, "aar-1in20");
  EXPECT_EQ(NewWheel(c, vehicle::kLeftRear).name, "aar-1in20");
  EXPECT_EQ(NewWheel(c, vehicle::kRightRear).name, "heumann");
  EXPECT_EQ(RailOf(c, true).name, "rail-132re");
  EXPECT_EQ(RailOf(c, false).name, "uic60");
  // Each wheel is gauged from its own back face (its first point).
  EXPECT_EQ(c.measures[vehicle::kRightRear].taping_from_back_m,
            -profile::BuiltinProfile("heumann")->y_m.front());
  EXPECT_EQ(c.measures[vehicle::kLeftFront].taping_from_back_m,
            -profile::BuiltinProfile("aar-1in20")->y_m.front());

  for (const auto& [json, error] : std::vector<std::pair<std::string, std::string>>{
           {R"({"wheel_profiles": {"lr": {"name": "nope"}}})",
            "wheel_profiles.lr.name: no profile named 'nope'"},
           {R"({"wheel_profiles": {"rf": {"name": "uic60"}}})",
            "wheel_profiles.rf.name: 'uic60' is a rail profile, not a wheel"},
           {R"({"right_rail_profile": {"name": "s1002"}})",
            "right_rail_profile.name: 's1002' is a wheel profile, not a rail"},
           {R"({"wheel_profiles": {"lf": {"inline": {"y_m": [0.0, 0.01], "z_m": [0.0]}}}})",
            "wheel_profiles.lf.inline: "}}) {
    v1::JobSpec bad = spec;
    v1::JobSpec more;
    ASSERT_EQ(api::ParseCaseJson(json, &more), std::nullopt) << json;
    bad.MergeFrom(more);
    Case k;
    const auto e = api::ToCase(bad, api::BuiltinProfiles(), &k);
    ASSERT_TRUE(e.has_value()) << json;
    EXPECT_EQ(e->rfind(error, 0), 0u) << *e;
  }

  // Every wheel given its own profile, the case's own: the same run to the bit, wear included.
  v1::JobSpec plain;
  ASSERT_EQ(api::ParseCaseJson(R"({"wheel_profile": {"name": "aar-1in20"},
      "rail_profile": {"name": "rail-132re"}, "speed_m_per_s": 20, "simulated_time_s": 0.5,
      "track": {"fra_class": 4}, "wear": {"scale_factor": 0.03}})",
                               &plain),
            std::nullopt);
  v1::JobSpec same = plain;
  for (v1::ProfileRef* r :
       {same.mutable_wheel_profiles()->mutable_lf(), same.mutable_wheel_profiles()->mutable_rf(),
        same.mutable_wheel_profiles()->mutable_lr(), same.mutable_wheel_profiles()->mutable_rr()}) {
    r->set_name("aar-1in20");
  }
  same.mutable_right_rail_profile()->set_name("rail-132re");
  Case a, b;
  ASSERT_EQ(api::ToCase(plain, api::BuiltinProfiles(), &a), std::nullopt);
  ASSERT_EQ(api::ToCase(same, api::BuiltinProfiles(), &b), std::nullopt);
  const CaseResult ra = RunCase(a), rb = RunCase(b);
  ASSERT_EQ(ra.history.values.size(), rb.history.values.size());
  EXPECT_EQ(ra.history.values, rb.history.values);
  for (int w = 0; w < 4; ++w) {
    EXPECT_GT(ra.wheels[w].volume_m3, 0.0);
    EXPECT_EQ(ra.wheels[w].volume_m3, rb.wheels[w].volume_m3);
  }
}

}  // namespace
}  // namespace wheelwear::simulation
