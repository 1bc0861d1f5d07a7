// Both wheels of a wheelset at a prescribed position (api/wheelset_contact.h; issue 17,
// part 4). References: each wheel's vertical force projected here by hand from the patches'
// normal and lateral forces at their plane angles (the figure of a wheel on an inclined plane),
// mirror symmetry, the rigid-slip creepages' closed forms on the tread, full slip giving mu N,
// and an equivalent placement of the wheels (a flange back moved by 1 mm on each wheel is a
// back-to-back 2 mm shorter); and CONTACT's full half-space solution of the Manchester
// benchmark on the same profiles.
#include "api/wheelset_contact.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "sim/core/constants.h"
#include "sim/profile/formats.h"
#include "tests/support/test_data.h"

namespace wheelwear::api {
namespace {

namespace v1 = wheelwear::v1;

v1::EvaluateWheelsetContactRequest Request(double shift_m, double yaw_rad = 0,
                                           v1::ContactModel model = v1::CONTACT_MODEL_HERTZ) {
  v1::EvaluateWheelsetContactRequest r;
  r.set_contact_model(model);
  r.mutable_left_wheel()->set_name("aar-1in20");
  r.mutable_left_rail()->set_name("rail-132re");
  r.set_shift_m(shift_m);
  r.set_yaw_rad(yaw_rad);
  r.set_vertical_load_n(60e3);
  r.set_speed_m_per_s(20);
  return r;
}

v1::EvaluateWheelsetContactResponse Evaluate(const v1::EvaluateWheelsetContactRequest& r) {
  v1::EvaluateWheelsetContactResponse out;
  const Status s = EvaluateWheelsetContact(r, BuiltinProfiles(), &out);
  EXPECT_TRUE(s.ok()) << s.message();
  return out;
}

// At zero yaw the lateral direction of a contact plane inclined by gamma is (0, cos, +/-sin):
// the vertical force is N cos(gamma) + fy sin(gamma) on the left, N cos(gamma) - fy sin(gamma)
// on the right, gamma = delta +/- roll.
double VerticalByHand(const v1::WheelsetContactWheel& w, bool left, double roll) {
  double sum = 0;
  for (const auto& p : w.patches()) {
    const double g = p.contact_angle_rad() + (left ? roll : -roll);
    sum += p.normal_force_n() * std::cos(g) + (left ? 1 : -1) * p.fy_n() * std::sin(g);
  }
  return sum;
}

// The tests that hold whatever the patch model.
constexpr v1::ContactModel kModels[] = {v1::CONTACT_MODEL_HERTZ, v1::CONTACT_MODEL_KIK_PIOTROWSKI};

TEST(WheelsetContact, EachWheelIsPressedToItsLoad) {
  for (const auto model : kModels) {
    for (const double shift : {0.0, 0.004, -0.006, 0.0085}) {
      SCOPED_TRACE(v1::ContactModel_Name(model));
      const auto r = Evaluate(Request(shift, 0, model));
      // The roll the response reports includes the approaches' difference; the frames are at the
      // rigid roll, which differs from it by less than 1e-3 rad here.
      EXPECT_NEAR(VerticalByHand(r.left(), true, r.roll_rad()), 60e3, 60e3 * 2e-3) << shift;
      EXPECT_NEAR(VerticalByHand(r.right(), false, r.roll_rad()), 60e3, 60e3 * 2e-3) << shift;
      EXPECT_NEAR(r.left().vertical_force_n(), 60e3, 1e-6);
      EXPECT_NEAR(r.right().vertical_force_n(), 60e3, 1e-6);
    }
  }
}

TEST(WheelsetContact, ACentredWheelsetIsItsOwnMirrorImage) {
  for (const auto model : kModels) {
    SCOPED_TRACE(v1::ContactModel_Name(model));
    const auto r = Evaluate(Request(0.0, 0, model));
    ASSERT_EQ(r.left().patches_size(), r.right().patches_size());
    EXPECT_NEAR(r.roll_rad(), 0.0, 1e-12);
    for (int k = 0; k < r.left().patches_size(); ++k) {
      const auto &l = r.left().patches(k), &q = r.right().patches(k);
      EXPECT_NEAR(l.track_lateral_m(), -q.track_lateral_m(), 1e-12);
      EXPECT_NEAR(l.normal_force_n(), q.normal_force_n(), 1e-6);
      EXPECT_NEAR(l.fx_n(), q.fx_n(), 1e-6);
      EXPECT_NEAR(l.fy_n(), -q.fy_n(), 1e-6);
      EXPECT_NEAR(l.creepage().spin_per_m(), -q.creepage().spin_per_m(), 1e-12);
      EXPECT_NEAR(l.mz_n_m(), -q.mz_n_m(), 1e-6);
      EXPECT_NEAR(l.area_m2(), q.area_m2(), 1e-12);
    }
  }
}

// A wheelset shifted left and yawed is the mirror image of one shifted right and yawed the
// other way: the left wheel of one is the right wheel of the other, lateral forces, spin and spin
// moments reversed (the non-Hertzian patch's strips are mirrored with the wheel).
TEST(WheelsetContact, AShiftedWheelsetIsTheMirrorImageOfTheOpposite) {
  for (const auto model : kModels) {
    SCOPED_TRACE(v1::ContactModel_Name(model));
    const auto a = Evaluate(Request(0.005, 2e-3, model));
    const auto b = Evaluate(Request(-0.005, -2e-3, model));
    ASSERT_EQ(a.left().patches_size(), b.right().patches_size());
    EXPECT_NEAR(a.roll_rad(), -b.roll_rad(), 1e-9);
    for (int k = 0; k < a.left().patches_size(); ++k) {
      const auto &l = a.left().patches(k), &q = b.right().patches(k);
      EXPECT_NEAR(l.normal_force_n(), q.normal_force_n(), 1e-3);
      EXPECT_NEAR(l.fx_n(), q.fx_n(), 1e-3);
      EXPECT_NEAR(l.fy_n(), -q.fy_n(), 1e-3);
      EXPECT_NEAR(l.mz_n_m(), -q.mz_n_m(), 1e-6);
      EXPECT_NEAR(l.max_pressure_pa(), q.max_pressure_pa(), 1e-3);
    }
  }
}

// On the new AAR tread the gap is close to quadratic: the non-Hertzian patch stays near the
// Hertz ellipse, within the method's own difference from Hertz on quadratic gaps (area up to
// +20 %, peak pressure down to -17 % for curvature ratios 0.1-20, docs/model.md), and the creep
// forces of a yawed wheelset agree within 15 %.
TEST(WheelsetContact, OnANewTreadTheNonHertzianPatchIsNearHertz) {
  const auto h = Evaluate(Request(0.002, 2e-3, v1::CONTACT_MODEL_HERTZ));
  const auto k = Evaluate(Request(0.002, 2e-3, v1::CONTACT_MODEL_KIK_PIOTROWSKI));
  ASSERT_EQ(h.left().patches_size(), k.left().patches_size());
  const auto &ph = h.left().patches(0), &pk = k.left().patches(0);
  EXPECT_EQ(pk.model(), "KIK_PIOTROWSKI");
  EXPECT_EQ(ph.model(), "HERTZ");
  EXPECT_EQ(pk.flags_size(), 0);
  EXPECT_NEAR(pk.area_m2() / ph.area_m2(), 1.0, 0.2);
  EXPECT_NEAR(pk.max_pressure_pa() / ph.max_pressure_pa(), 1.0, 0.17);
  EXPECT_NEAR(pk.fy_n() / ph.fy_n(), 1.0, 0.15);
  EXPECT_NEAR(pk.normal_force_n() / ph.normal_force_n(), 1.0, 0.01);
}

// On the tread the rigid slip has the thesis' forms (B.17): turning at V over the contact's own
// radius rolls free of longitudinal creep, and a small yaw psi gives the lateral creepage -psi.
TEST(WheelsetContact, TreadCreepagesHaveTheClosedForms) {
  auto probe = Evaluate(Request(0.0));
  const double radius_guess = 0.4191;  // the thesis' nominal radius (16.5 in)
  ASSERT_EQ(probe.left().patches_size(), 1);
  auto request = Request(0.0, 2e-3);
  // The contact's rolling radius, from the longitudinal creepage at the nominal pitch rate,
  // (V - Omega r) / V = (r0 - r) / r0.
  const double r_contact = radius_guess * (1 - probe.left().patches(0).creepage().longitudinal());
  request.set_pitch_rate_rad_per_s(20.0 / r_contact);
  const auto r = Evaluate(request);
  const auto& p = r.left().patches(0);
  // Free of it but for the yaw's second order, 1 - cos(psi) = 2e-6.
  EXPECT_NEAR(p.creepage().longitudinal(), 0.0, 4e-6);
  EXPECT_NEAR(p.creepage().lateral(), -2e-3, 2e-3 * 0.01);
  // The spin of a coned wheel: -sin(delta) / r on the left (Omega sin delta over V).
  EXPECT_NEAR(p.creepage().spin_per_m(), -std::sin(p.contact_angle_rad()) / r_contact,
              1e-3 * std::abs(p.creepage().spin_per_m()));
}

// A yaw of 0.05 rad slides the tread patches entirely: the creep force is mu N.
TEST(WheelsetContact, FullSlipGivesMuN) {
  for (const auto model : kModels) {
    SCOPED_TRACE(v1::ContactModel_Name(model));
    auto request = Request(0.0, 0.05, model);
    request.set_friction_coefficient(0.3);
    const auto r = Evaluate(request);
    for (const auto* w : {&r.left(), &r.right()}) {
      ASSERT_GE(w->patches_size(), 1);
      const auto& p = w->patches(0);
      EXPECT_GT(p.slip_area_fraction(), 0.99);
      EXPECT_NEAR(std::hypot(p.fx_n(), p.fy_n()) / p.normal_force_n(), 0.3, 0.3 * 0.02);
    }
  }
}

// Towards its flange the left wheel touches on it at a steep angle, whose normal force exceeds
// the load: the flange carries the wheelset's guidance.
TEST(WheelsetContact, OnItsFlangeTheWheelCarriesTheGuidance) {
  for (const auto model : kModels) {
    SCOPED_TRACE(v1::ContactModel_Name(model));
    const auto r = Evaluate(Request(0.0085, 0.005, model));
    double flange_n = 0;
    for (const auto& p : r.left().patches()) {
      if (p.contact_angle_rad() > constants::kFlangeContactAngle_rad)
        flange_n += p.normal_force_n();
    }
    EXPECT_GT(flange_n, 60e3);
    EXPECT_LT(r.left().lateral_force_n(),
              -20e3);              // the rail pushes the wheelset back, to the right
    EXPECT_GT(r.roll_rad(), 0.0);  // the left wheel rides up its flange
  }
}

// Near the flange's onset the left wheel runs on tread and flange at once.
TEST(WheelsetContact, AtTheFlangeOnsetTwoPatchesCarryTheLoad) {
  int two = 0;
  for (double y = 0.0070; y < 0.0085; y += 5e-5) {
    const auto r = Evaluate(Request(y));
    if (r.left().patches_size() == 2) ++two;
  }
  EXPECT_GE(two, 1);
}

TEST(WheelsetContact, AFlangeBackMovedOnBothWheelsIsAShorterBackToBack) {
  // The AAR 1:20 profile's innermost point, its flange back, lies at y = -69.85 mm; 1 mm further
  // in on each wheel places the wheels as a back-to-back 2 mm shorter does.
  constexpr double kBack = -0.06985, kBackToBack = 1.3462;
  auto moved = Request(0.003, 1e-3), shorter = Request(0.003, 1e-3);
  moved.mutable_track()->set_wheelset_gauge_m(kBackToBack);
  moved.set_flange_back_y_m(kBack + 1e-3);
  shorter.mutable_track()->set_wheelset_gauge_m(kBackToBack - 2e-3);
  const auto a = Evaluate(moved), b = Evaluate(shorter), same = Evaluate(Request(0.003, 1e-3));
  ASSERT_EQ(a.left().patches_size(), b.left().patches_size());
  EXPECT_NEAR(a.roll_rad(), b.roll_rad(), 1e-9);
  for (int k = 0; k < a.left().patches_size(); ++k) {
    EXPECT_NEAR(a.left().patches(k).normal_force_n(), b.left().patches(k).normal_force_n(), 1e-3);
    EXPECT_NEAR(a.left().patches(k).wheel_lateral_m(), b.left().patches(k).wheel_lateral_m(), 1e-9);
    EXPECT_NEAR(a.left().patches(k).track_lateral_m(), b.left().patches(k).track_lateral_m(), 1e-9);
  }
  // And the move changes the answer (the test can fail): the wheels sit 1 mm further in.
  EXPECT_GT(
      std::abs(a.left().patches(0).wheel_lateral_m() - same.left().patches(0).wheel_lateral_m()),
      1e-4);
}

TEST(WheelsetContact, BadInputNamesTheField) {
  struct Bad {
    const char* field;
    void (*apply)(v1::EvaluateWheelsetContactRequest*);
  };
  const Bad cases[] = {
      {"vertical_load_n",
       [](v1::EvaluateWheelsetContactRequest* r) { r->set_vertical_load_n(-1); }},
      {"speed_m_per_s", [](v1::EvaluateWheelsetContactRequest* r) { r->set_speed_m_per_s(0); }},
      // Positive, but the creepages (slip over speed) would overflow: the fuzzer found it.
      {"speed_m_per_s",
       [](v1::EvaluateWheelsetContactRequest* r) { r->set_speed_m_per_s(1.8e-307); }},
      {"shift_m", [](v1::EvaluateWheelsetContactRequest* r) { r->set_shift_m(0.2); }},
      {"yaw_rad", [](v1::EvaluateWheelsetContactRequest* r) { r->set_yaw_rad(1); }},
      {"friction_coefficient",
       [](v1::EvaluateWheelsetContactRequest* r) { r->set_friction_coefficient(-0.1); }},
      {"flange_back_y_m", [](v1::EvaluateWheelsetContactRequest* r) { r->set_flange_back_y_m(1); }},
      {"profile_smoothing_m",
       [](v1::EvaluateWheelsetContactRequest* r) { r->set_profile_smoothing_m(-1e-3); }},
      {"left_wheel.name",
       [](v1::EvaluateWheelsetContactRequest* r) { r->mutable_left_wheel()->set_name("nope"); }},
      {"track.rail_gauge_m",
       [](v1::EvaluateWheelsetContactRequest* r) { r->mutable_track()->set_rail_gauge_m(3); }},
  };
  for (const Bad& b : cases) {
    auto r = Request(0.0);
    b.apply(&r);
    v1::EvaluateWheelsetContactResponse out;
    const Status s = EvaluateWheelsetContact(r, BuiltinProfiles(), &out);
    ASSERT_EQ(s.code(), Status::Code::kInvalidArgument) << b.field;
    EXPECT_EQ(s.message().rfind(b.field, 0), 0u) << s.message();
  }
}

// The geometry a request prepares is kept for the next with the same profiles, track and options
// (a sweep over positions): kept or made afresh, the answers are the same to the bit, and a
// wheel changed in one point, another track or more wheelsets than are kept each get their own.
TEST(WheelsetContact, KeptGeometryAnswersAsAFreshOne) {
  v1::EvaluateWheelsetContactRequest r = Request(0.003, 2e-3);
  const std::string first = Evaluate(r).SerializeAsString();
  EXPECT_EQ(Evaluate(r).SerializeAsString(), first);  // kept
  v1::EvaluateWheelsetContactRequest worn = r;
  auto* inline_wheel = worn.mutable_left_wheel()->mutable_inline_();
  const profile::Profile aar = *BuiltinProfiles()("aar-1in20", profile::ProfileKind::kWheel);
  for (size_t i = 0; i < aar.y_m.size(); ++i) {
    inline_wheel->add_y_m(aar.y_m[i]);
    // Tread worn 0.2 mm within 10 mm of the taping line: the contact at 3 mm moves.
    const double y = aar.y_m[i];
    inline_wheel->add_z_m(aar.z_m[i] + (y > -0.01 && y < 0.01 ? 2e-4 : 0.0));
  }
  inline_wheel->set_name("worn");
  v1::EvaluateWheelsetContactRequest wide = r;
  wide.mutable_track()->set_rail_gauge_m(1.440);
  const std::string a = Evaluate(worn).SerializeAsString();
  const std::string b = Evaluate(wide).SerializeAsString();
  EXPECT_NE(a, first);
  EXPECT_NE(b, first);
  EXPECT_NE(a, b);
  EXPECT_EQ(Evaluate(r).SerializeAsString(), first);  // made again: two are kept
  EXPECT_EQ(Evaluate(worn).SerializeAsString(), a);
}

// The Manchester contact benchmark, case A-2.2 (S1002 on UIC 60 at 1:40, 1435 mm gauge at 14 mm,
// back-to-back 1360 mm with the flange back at -70 mm, r0 = 460 mm, 10 kN per wheel, G = 82 GPa,
// nu = 0.28, mu = 0.3, V = 2 m/s), left wheel, as CONTACT solves it with the full half-space
// theory: github.com/eve70a/CONTACT, examples/mbench_a22_left.inp and .ref_out (Apache 2.0, the
// source of tests/data/profiles). CONTACT takes the profiles' points as given
// (profile_smoothing_m 0 here) and its y axis points right, z down: its y_ws = 0.5 mm and yaw
// 1.2 mrad are our shift -0.5 mm and yaw -1.2 mrad; its pitch rates are given. Its reference
// values, with the patch's extent from its element map (0.2 x 0.2 mm elements):
//   y_ws 0:   contact at 751.87 mm from the centre, 1291 elements (51.6 mm2), p_max 338.3 MPa,
//             Fs 253.7 N, Fx 0.28 N (on the rail);
//   y_ws 0.5: at 754.21 mm, 989 elements (39.6 mm2), p_max 395.3 MPa, Fx 887.1 N, Fs -2370 N.
// Kik and Piotrowski's patch comes within 6 % of its area and 8 % of its peak pressure, and the
// lateral force within 2 %. What it misses, and is not asserted: at y_ws = 0 the patch is 15 mm
// wide with two lobes, and CONTACT's longitudinal force nearly cancels (0.28 N) where ours is
// -300 N (-385 N with one creepage for the whole patch, before each strip rolled at its own
// radius), its spin moment 2.8 times ours. Hertz's patch is a third of the area and three times
// the pressure.
TEST(WheelsetContact, ReproducesContactsManchesterBenchmarkA22) {
  auto load = [](const char* relative, profile::ProfileKind kind) {
    auto r = profile::ParseProfile(testing::ReadDataText(relative), kind, relative, relative);
    EXPECT_TRUE(r.profile.has_value()) << r.error;
    return ProfileToProto(*r.profile);
  };
  v1::EvaluateWheelsetContactRequest r;
  *r.mutable_left_wheel()->mutable_inline_() =
      load("profiles/S1002_v3.prw", profile::ProfileKind::kWheel);
  *r.mutable_left_rail()->mutable_inline_() =
      load("profiles/UIC60_v3.prr", profile::ProfileKind::kRail);
  r.mutable_track()->set_rail_gauge_m(1.435);
  r.mutable_track()->set_gauge_depth_m(0.014);
  r.mutable_track()->set_wheelset_gauge_m(1.360);
  r.mutable_track()->set_nominal_rolling_radius_m(0.460);
  r.mutable_track()->set_rail_cant_rad(0);  // the rail profile is inclined already
  r.set_flange_back_y_m(-0.070);
  r.set_profile_smoothing_m(0);
  r.set_vertical_load_n(10e3);
  r.set_speed_m_per_s(2);
  r.set_friction_coefficient(0.3);
  r.set_shear_modulus_pa(82e9);
  r.set_poisson_ratio(0.28);
  struct Case {
    double shift_m, yaw_rad, pitch_rate;
    double lateral_m, area_m2, p_max_pa, fy_n;
  };
  const Case cases[] = {{0.0, 0.0, 4.34811810, 0.75187, 51.64e-6, 338.3e6, 253.7},
                        {-0.0005, -0.0012, 4.34741340, 0.75421, 39.56e-6, 395.3e6, -2370}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.shift_m);
    r.set_shift_m(c.shift_m);
    r.set_yaw_rad(c.yaw_rad);
    r.set_pitch_rate_rad_per_s(c.pitch_rate);
    r.set_contact_model(v1::CONTACT_MODEL_KIK_PIOTROWSKI);
    const auto kp = Evaluate(r);
    ASSERT_EQ(kp.left().patches_size(), 1);
    const v1::WheelsetContactPatch& p = kp.left().patches(0);
    EXPECT_NEAR(p.track_lateral_m(), c.lateral_m, 1.5e-3);
    EXPECT_NEAR(p.area_m2(), c.area_m2, 0.06 * c.area_m2);
    EXPECT_NEAR(p.max_pressure_pa(), c.p_max_pa, 0.09 * c.p_max_pa);
    EXPECT_NEAR(p.fy_n(), c.fy_n, 0.02 * std::abs(c.fy_n));
    r.set_contact_model(v1::CONTACT_MODEL_HERTZ);
    const auto hertz = Evaluate(r);
    const v1::WheelsetContactPatch& h = hertz.left().patches(0);
    EXPECT_LT(h.area_m2(), 0.5 * c.area_m2);
    EXPECT_GT(h.max_pressure_pa(), 2 * c.p_max_pa);
  }
  // At y_ws 0.5 mm the patch is one lobe on the tread, and the longitudinal force agrees too
  // (-842 N: 5 %).
  r.set_contact_model(v1::CONTACT_MODEL_KIK_PIOTROWSKI);
  EXPECT_NEAR(Evaluate(r).left().patches(0).fx_n(), -887.1, 0.06 * 887.1);
}

}  // namespace
}  // namespace wheelwear::api
