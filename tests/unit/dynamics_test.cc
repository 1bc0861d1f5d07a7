#include "sim/vehicle/dynamics.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <numbers>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "sim/contact/hertz.h"
#include "sim/contact/kalker.h"
#include "sim/core/units.h"
#include "sim/profile/builtin.h"

namespace wheelwear::vehicle {
namespace {

constexpr double kPi = std::numbers::pi;

struct Rig {
  explicit Rig(double speed_m_per_s, double amplitude_multiplier = 0.0, int fra_class = 5,
               std::uint64_t seed = 7,
               track::AlignmentScale scale = track::AlignmentScale::kAsPrinted) {
    const auto w = *profile::BuiltinProfile("aar-1in20");
    const auto r = *profile::BuiltinProfile("rail-132re");
    table = geometry::WheelsetGeometry(w, w, r, r, geometry::TrackSetup{}).CalcTable();
    setup.parameters = EmptyHopperCar();
    setup.speed_m_per_s = speed_m_per_s;
    track::AlignmentSpec spec;
    spec.fra_class = fra_class;
    spec.amplitude_multiplier = amplitude_multiplier;
    spec.seed = seed;
    spec.scale = scale;
    alignment = std::make_unique<track::Alignment>(spec, -5.0, speed_m_per_s * 12 + 5);
    model = std::make_unique<HalfCarModel>(setup, &table, &table, alignment.get());
  }
  geometry::ContactTable table;
  HalfCarSetup setup;
  std::unique_ptr<track::Alignment> alignment;
  std::unique_ptr<HalfCarModel> model;
};

// A rigid truck on no suspension: the lateral suspension, the centre plate's friction and
// damping gone, the warp locked.
void MakeRigidTruck(HalfCarParameters* p) {
  p->lateral_stiffness_n_per_m = 0;
  p->lateral_damping_n_s_per_m = 0;
  p->centreplate_breakout_n_m = 0;
  p->centreplate_damping_n_m_s_per_rad = 0;
  p->warp_stiffness_n_m_per_rad = 1e9;
  p->warp_damping_n_m_s_per_rad = 0;
}

// The kinematic (Klingel) wavelength of a bogie, 2 pi sqrt(e r0/lambda (1 + (f22/f11)(L/e)^2))
// (Wickens, Fundamentals of Rail Vehicle Dynamics, 2003, section 3.3), with lambda = 0.05 (the
// 1:20 taper), e and r0 from the contact table and f22/f11 = C22/C11 of Kalker's table for the
// tread patch of the empty car (a/b about 1.3 at nu = 0.3: 0.91).
double KlingelTruckWavelength(const Rig& rig, const HalfCarModel& model) {
  const geometry::GeometryLookup g = rig.table.Lookup(0.0);
  const double e = 0.5 * (g.left.main().arm_m + g.right.main().arm_m);
  const double r0 = model.nominal_radius_m(0);
  const double l = rig.setup.parameters.half_wheelbase_m;
  return 2 * kPi * std::sqrt(e * r0 / 0.05 * (1 + 0.91 * l * l / (e * e)));
}

// The static load per wheel: half of a wheelset's share of the empty car, 6345.8 lb in the
// thesis' Fig. 18 (its normal force for the full-slip example), which is 394.15 slug times the
// thesis' g = 32.2 ft/s^2, halved.
TEST(HalfCar, StaticWheelLoadMatchesTheThesis) {
  const double thesis_g = 32.2 * 0.3048;
  EXPECT_NEAR(0.5 * WheelsetLoadN(EmptyHopperCar(), thesis_g) / 4.4482216, 6345.8, 0.5);
}

// At rest on perfect track nothing moves: the lateral, yaw, warp and car body states stay zero (to
// rounding: the two wheels' numbers take slightly different floating-point paths). Only the
// wheelsets' rolling speed settles a hair below free rolling: the spin moments about the tilted
// contact normals have components along the axle (A.34, A.36) which add on the two sides.
TEST(HalfCar, AtRestOnPerfectTrackNothingMoves) {
  Rig rig(20.1168);
  DynamicsOptions options;
  options.simulated_time_s = 1.0;
  DynamicsRun run(rig.model.get(), options);
  while (!run.done()) run.Step();
  for (int i : {kYT, kPsiT, kPsiW, kYC, kPhiC, kYTDot, kPsiTDot, kPsiWDot, kYCDot, kPhiCDot}) {
    EXPECT_NEAR(run.state()[static_cast<size_t>(i)], 0.0, 1e-15) << i;
  }
  const double omega = 20.1168 / rig.model->nominal_radius_m(0);
  EXPECT_LT(std::abs(run.state()[kBetaFDot]), 1e-6 * omega);
  EXPECT_LT(run.summary().max_abs_lateral_front_m, 1e-15);
}

// A rigid truck rolling slowly runs with the kinematic (Klingel) wavelength of a bogie. The step
// is small because the wheelsets' spin mode is stiff at low speed (eigenvalue about
// 2 R^2 f11 / (I V), docs/model.md).
TEST(HalfCar, RigidTruckRollsWithItsKinematicWavelength) {
  Rig rig(3.0);
  MakeRigidTruck(&rig.setup.parameters);
  HalfCarModel model(rig.setup, &rig.table, &rig.table, rig.alignment.get());
  DynamicsOptions options;
  options.time_step_s = 1e-4;
  options.simulated_time_s = 20.0;
  DynamicsRun run(&model, options);
  State x{};
  x[kYT] = 2e-3;
  run.SetInitialState(x);
  std::vector<double> crossings;
  double prev = x[kYT];
  while (!run.done()) {
    run.Step();
    const double y = run.state()[kYT];
    if ((prev < 0) != (y < 0)) crossings.push_back(run.time() * rig.setup.speed_m_per_s);
    prev = y;
  }
  ASSERT_GE(crossings.size(), 3u);
  const double measured = crossings[2] - crossings[0];
  const double expected = KlingelTruckWavelength(rig, model);
  EXPECT_NEAR(measured / expected, 1.0, 0.03) << measured << " vs " << expected;
}

// The eigenvalues of the model linearised at rest on perfect track: a central-difference
// Jacobian of the right-hand side (steps of 1e-7 in every state, within the linear range of the
// creep forces and of the contact table's rows; the centre-plate slider, far from breakout, acts
// as its spring).
Eigen::VectorXcd RestEigenvalues(const HalfCarModel& model) {
  constexpr double h = 1e-7;
  Eigen::MatrixXd jacobian(kStateSize, kStateSize);
  for (int j = 0; j < kStateSize; ++j) {
    State plus{}, minus{}, f_plus{}, f_minus{};
    plus[static_cast<size_t>(j)] = h;
    minus[static_cast<size_t>(j)] = -h;
    model.Derivative(plus, 0.0, &f_plus);
    model.Derivative(minus, 0.0, &f_minus);
    for (int i = 0; i < kStateSize; ++i) {
      jacobian(i, j) = (f_plus[static_cast<size_t>(i)] - f_minus[static_cast<size_t>(i)]) / (2 * h);
    }
  }
  return Eigen::EigenSolver<Eigen::MatrixXd>(jacobian, false).eigenvalues();
}

// The kinematic mode: the oscillatory eigenvalue with the largest real part.
std::complex<double> KinematicMode(const Eigen::VectorXcd& eigenvalues) {
  std::complex<double> best(-1e300, 0);
  for (const auto& l : eigenvalues) {
    if (l.imag() > 1e-6 && l.real() > best.real()) best = l;
  }
  return best;
}

// The rigid truck of the test above, linearised: its kinematic eigenvalue oscillates at
// 2 pi V / (Klingel's truck wavelength) (the same closed form and inputs) and, without damping
// from the suspension, is nearly undamped at this low speed.
TEST(HalfCar, LinearisedRigidTruckHasKlingelsFrequency) {
  Rig rig(3.0);
  MakeRigidTruck(&rig.setup.parameters);
  HalfCarModel model(rig.setup, &rig.table, &rig.table, rig.alignment.get());
  const std::complex<double> mode = KinematicMode(RestEigenvalues(model));
  const double wavelength = KlingelTruckWavelength(rig, model);
  EXPECT_NEAR(mode.imag() / (2 * kPi * 3.0 / wavelength), 1.0, 0.03) << mode;
  // Klingel's motion is the creep-dominated limit, an undamped oscillation; the inertias add a
  // damping that vanishes with the speed (0.13 % of critical here).
  EXPECT_LT(std::abs(mode.real()) / std::abs(mode), 0.01) << mode;
}

// The empty car on its suspension, its centre plate slipping freely (breakout 0: the thesis'
// 606 ft-lb is passed at 12 urad of relative yaw, so on random track it slips nearly always):
// stable at 45 mph, and the linear critical speed (the kinematic mode's real part crossing zero,
// by bisection on the speed) between 80 and 100 mph, as the time-domain runs on perfect track
// found (docs/model.md). Stuck (linearised about rest with the default breakout), the centre
// plate's stiffness locks the truck's yaw to the car body and no kinematic oscillation is left.
TEST(HalfCar, LinearCriticalSpeedLiesBetween80And100Mph) {
  constexpr double kMph = units::kMetrePerSecondPerMph;
  auto mode_at = [](double speed_m_per_s, bool slipping) {
    Rig rig(speed_m_per_s);
    if (slipping) rig.setup.parameters.centreplate_breakout_n_m = 0;
    const HalfCarModel model(rig.setup, &rig.table, &rig.table, rig.alignment.get());
    return KinematicMode(RestEigenvalues(model));
  };
  const std::complex<double> at45 = mode_at(45 * kMph, true);
  EXPECT_LT(at45.real(), 0.0) << at45;
  const std::complex<double> stuck = mode_at(45 * kMph, false);
  EXPECT_GT(std::abs(stuck.imag()), 5 * std::abs(at45.imag())) << stuck;  // only fast modes
  double lo = 45 * kMph, hi = 120 * kMph;
  ASSERT_GT(mode_at(hi, true).real(), 0.0);
  for (int it = 0; it < 12; ++it) {
    const double mid = 0.5 * (lo + hi);
    (mode_at(mid, true).real() < 0 ? lo : hi) = mid;
  }
  const double critical_mph = 0.5 * (lo + hi) / kMph;
  std::printf("linear critical speed %.1f mph; kinematic mode at 45 mph: %.2f Hz, damping %.3f\n",
              critical_mph, at45.imag() / (2 * kPi), -at45.real() / std::abs(at45));
  EXPECT_GT(critical_mph, 80.0);
  EXPECT_LT(critical_mph, 100.0);
}

// An independently written linear model of the same equations: the matrices of (C.82) (the
// thesis' own M, C and K, with K_CPsi = K_theta for a stuck centre plate, or 0 for one that slips
// freely: breakout 0)
// with the wheelset forces of (A.75), (A.76) and (A.50) linearised by hand about the centred
// position: Kalker's linear theory (f11 = G c^2 C11, f22 = G c^2 C22, f23 = G c^3 C23,
// f33 = G c^4 C33) instead of FASTSIM, the Hertz patch of the static load, and the slopes of the
// contact table at zero shift. Returns the first-order system in the model's state order, with
// the rail alignment as its input.
struct LinearSystem {
  Eigen::MatrixXd a;  // dx/dt = a x + b u + curvature kappa
  Eigen::MatrixXd b;  // u = (r_f, r_f', r_r, r_r'): the alignment at the wheelsets and its slope
  // A circular curve's forcing per unit curvature, in the track-following frame: the wheelsets'
  // yaw -/+ kappa L from their local tangents, the chord offset kappa L^2 / 2, the frame's
  // turning V kappa in the yaw rate of the creepages (at balanced cant: no lateral forcing).
  Eigen::VectorXd curvature;
};
LinearSystem LinearModel(const Rig& rig) {
  const HalfCarParameters& p = rig.setup.parameters;
  const double v = rig.setup.speed_m_per_s;
  const ContactMaterial& mat = rig.setup.material;
  const double g_mod = mat.shear_modulus_pa();
  // Geometry at zero shift, and its slopes (central differences within the tread's linear range).
  const geometry::GeometryLookup g0 = rig.table.Lookup(0.0);
  constexpr double dy = 2e-4;
  const geometry::GeometryLookup gp = rig.table.Lookup(dy), gm = rig.table.Lookup(-dy);
  const double r0 = 0.5 * (g0.left.main().rolling_radius_m + g0.right.main().rolling_radius_m);
  const double e = 0.5 * (g0.left.main().arm_m + g0.right.main().arm_m);
  const double delta0 = g0.left.main().contact_angle_rad;
  const double drl = (gp.left.main().rolling_radius_m - gm.left.main().rolling_radius_m) / (2 * dy);
  const double drr =
      (gp.right.main().rolling_radius_m - gm.right.main().rolling_radius_m) / (2 * dy);
  const double ddl =
      (gp.left.main().contact_angle_rad - gm.left.main().contact_angle_rad) / (2 * dy);
  const double ddr =
      (gp.right.main().contact_angle_rad - gm.right.main().contact_angle_rad) / (2 * dy);
  const double dphi = (gp.roll_rad - gm.roll_rad) / (2 * dy);
  const double w = WheelsetLoadN(p);
  const double n0 = 0.5 * w / std::cos(delta0);
  const contact::HertzResult h = contact::CalcWheelRailHertz(
      r0, delta0, g0.left.main().wheel_radius_m, g0.left.main().rail_radius_m, n0,
      mat.youngs_modulus_pa, mat.poisson_ratio);
  const double c = std::sqrt(h.patch.a_m * h.patch.b_m);
  const contact::KalkerCoefficients k =
      contact::CalcKalkerCoefficients(h.patch.a_m / h.patch.b_m, mat.poisson_ratio);
  const double f11 = g_mod * c * c * k.c11, f22 = g_mod * c * c * k.c22;
  const double f23 = g_mod * c * c * c * k.c23, f33 = g_mod * c * c * c * c * k.c33;
  // The static spin -/+ delta0/r0 of the coned wheels gives opposite lateral forces and spin
  // moments; they scale with the load as c^3 (N) and c^4 (N^4/3).
  const double fy0_l = f23 * delta0 / r0, fy0_r = -fy0_l;
  const double mz0_l = f33 * delta0 / r0, mz0_r = -mz0_l;

  struct Forces {
    double lateral, yaw, spin;
  };
  // The perturbation of one wheelset's force, yaw moment and axle torque.
  // y, yd: the wheelset's lateral shift and rate relative to the rails; yd_abs, psi: absolute
  // rate and yaw; psi_rel: yaw relative to the rails' direction.
  auto wheelset = [&](double y, double yd, double yd_abs, double psi, double psi_rel, double psid,
                      double betad) {
    const double eta = (yd_abs + r0 * dphi * yd) / v - psi;
    const double xi_l = -drl * y / r0 - betad * r0 / v - e * psid / v;
    const double xi_r = -drr * y / r0 - betad * r0 / v + e * psid / v;
    const double sp_l = psid / v - ddl * y / r0, sp_r = psid / v + ddr * y / r0;
    const double fx_l = -f11 * xi_l, fx_r = -f11 * xi_r;
    double fy_l = -f22 * eta - f23 * sp_l, fy_r = -f22 * eta - f23 * sp_r;
    double mz_l = f23 * eta - f33 * sp_l, mz_r = f23 * eta - f33 * sp_r;
    const double dg_l = (ddl + dphi) * y, dg_r = (ddr - dphi) * y;
    // Load transfer (A.67)-(A.68) and the loads' change with the contact angles.
    const double transfer = 0.5 * dphi * y * (fy0_l - fy0_r) -
                            (r0 * (fy_l + fy_r) + drr * y * fy0_r + drl * y * fy0_l) / (2 * e);
    const double dn_l = transfer / std::cos(delta0) + n0 * std::tan(delta0) * dg_l;
    const double dn_r = -transfer / std::cos(delta0) + n0 * std::tan(delta0) * dg_r;
    fy_l += fy0_l * dn_l / n0;
    fy_r += fy0_r * dn_r / n0;
    mz_l += 4.0 / 3.0 * mz0_l * dn_l / n0;
    mz_r += 4.0 / 3.0 * mz0_r * dn_r / n0;
    Forces f;
    f.lateral = std::cos(delta0) * (fy_l + fy_r) -
                std::sin(delta0) * (fy0_l * dg_l + fy0_r * dg_r) -
                std::sin(delta0) * (dn_l - dn_r) - n0 * std::cos(delta0) * (dg_l - dg_r);
    f.yaw = e * (fx_r - fx_l) + mz_l + mz_r + e * w * delta0 * psi_rel;
    f.spin = -r0 * (fx_l + fx_r) - (mz_l * std::sin(delta0) + mz0_l * std::cos(delta0) * dg_l) +
             (mz_r * std::sin(delta0) + mz0_r * std::cos(delta0) * dg_r);
    return f;
  };

  // (C.82): q = (Y_T, Psi_T, Psi_W, Y_C, Phi_C).
  const double l = p.half_wheelbase_m, d = p.half_sideframe_spacing_m, h2 = p.h2_m;
  const double mt = 2 * p.wheelset_mass_kg + 2 * p.sideframe_mass_kg;
  const double itt = 2 * p.wheelset_mass_kg * l * l + 2 * p.wheelset_yaw_inertia_kg_m2 +
                     2 * p.sideframe_yaw_inertia_kg_m2 + p.bolster_yaw_inertia_kg_m2;
  const double itw = 2 * p.wheelset_yaw_inertia_kg_m2 + p.bolster_yaw_inertia_kg_m2;
  const double iww = 2 * p.sideframe_mass_kg * d * d + 2 * p.wheelset_yaw_inertia_kg_m2 +
                     p.bolster_yaw_inertia_kg_m2;
  const double mb = p.bolster_mass_kg, mbc = mb + 0.5 * p.carbody_mass_kg;
  const double icc =
      mb * h2 * h2 + p.bolster_roll_inertia_kg_m2 + 0.5 * p.carbody_roll_inertia_kg_m2;
  const double cby = p.lateral_damping_n_s_per_m, kby = p.lateral_stiffness_n_per_m;
  const double cbz = p.vertical_damping_n_s_per_m, kbz = p.vertical_stiffness_n_per_m;
  const double ccp = p.centreplate_damping_n_m_s_per_rad;
  const double kcp = p.centreplate_breakout_n_m > 0 ? p.centreplate_stiffness_n_m_per_rad : 0.0;
  const double cbc = p.warp_damping_n_m_s_per_rad + ccp, kbc = p.warp_stiffness_n_m_per_rad + kcp;
  const double ccc = 2 * cby * h2 * h2 + 2 * cbz * d * d, kcc = 2 * kby * h2 * h2 + 2 * kbz * d * d;
  Eigen::Matrix<double, 5, 5> m, cm, km;
  m << mt, 0, 0, 0, 0, 0, itt, itw, 0, 0, 0, itw, iww, 0, 0, 0, 0, 0, mbc, mb * h2, 0, 0, 0,
      mb * h2, icc;
  cm << 2 * cby, 0, 0, -2 * cby, -2 * cby * h2, 0, ccp, ccp, 0, 0, 0, ccp, cbc, 0, 0, -2 * cby, 0,
      0, 2 * cby, 2 * cby * h2, -2 * cby * h2, 0, 0, 2 * cby * h2, ccc;
  km << 2 * kby, 0, 0, -2 * kby, -2 * kby * h2, 0, kcp, kcp, 0, 0, 0, kcp, kbc, 0, 0, -2 * kby, 0,
      0, 2 * kby, 2 * kby * h2, -2 * kby * h2, 0, 0, 2 * kby * h2, kcc;
  const Eigen::Matrix<double, 5, 5> m_inv = m.inverse();

  // dx/dt for a state x and the alignment u = (r_f, r_f', r_r, r_r') at the wheelsets: position
  // and slope d r/d x (its rate is V r').
  auto derivative = [&](const State& x, const std::array<double, 4>& u, double kappa) {
    Eigen::Matrix<double, 5, 1> q, qd;
    q << x[kYT], x[kPsiT], x[kPsiW], x[kYC], x[kPhiC];
    qd << x[kYTDot], x[kPsiTDot], x[kPsiWDot], x[kYCDot], x[kPhiCDot];
    const double psi = x[kPsiT] + x[kPsiW], psid = x[kPsiTDot] + x[kPsiWDot];
    const double chord = 0.5 * kappa * l * l;
    const double yf = x[kYT] + l * x[kPsiT] - u[0] - chord;
    const double yr = x[kYT] - l * x[kPsiT] - u[2] - chord;
    const double ydf = x[kYTDot] + l * x[kPsiTDot], ydr = x[kYTDot] - l * x[kPsiTDot];
    const double turn = psid + v * kappa;
    const Forces ff = wheelset(yf, ydf - v * u[1], ydf, psi - kappa * l, psi - u[1] - kappa * l,
                               turn, x[kBetaFDot]);
    const Forces fr = wheelset(yr, ydr - v * u[3], ydr, psi + kappa * l, psi - u[3] + kappa * l,
                               turn, x[kBetaRDot]);
    // The mean wheelset roll drives the car body's roll (right-hand side of C.82).
    const double roll = dphi * 0.5 * (yf + yr);
    const double roll_rate = dphi * 0.5 * (ydf - v * u[1] + ydr - v * u[3]);
    Eigen::Matrix<double, 5, 1> rhs;
    rhs << ff.lateral + fr.lateral, ff.yaw + fr.yaw + (ff.lateral - fr.lateral) * l,
        ff.yaw + fr.yaw, 0, 2 * cbz * d * d * roll_rate + 2 * kbz * d * d * roll;
    const Eigen::Matrix<double, 5, 1> qdd = m_inv * (rhs - cm * qd - km * q);
    State dx{};
    for (int i = 0; i < 5; ++i) {
      dx[static_cast<size_t>(kYT + i)] = qd(i);
      dx[static_cast<size_t>(kYTDot + i)] = qdd(i);
    }
    dx[kBetaF] = x[kBetaFDot];
    dx[kBetaFDot] = ff.spin / p.wheelset_spin_inertia_kg_m2;
    dx[kBetaR] = x[kBetaRDot];
    dx[kBetaRDot] = fr.spin / p.wheelset_spin_inertia_kg_m2;
    return dx;
  };
  LinearSystem sys;
  sys.a = Eigen::MatrixXd::Zero(kStateSize, kStateSize);
  sys.b = Eigen::MatrixXd::Zero(kStateSize, 4);
  for (int j = 0; j < kStateSize; ++j) {
    State x{};
    x[static_cast<size_t>(j)] = 1.0;
    const State dx = derivative(x, {0, 0, 0, 0}, 0.0);
    for (int i = 0; i < kStateSize; ++i) sys.a(i, j) = dx[static_cast<size_t>(i)];
  }
  for (int j = 0; j < 4; ++j) {
    std::array<double, 4> u{};
    u[static_cast<size_t>(j)] = 1.0;
    const State dx = derivative(State{}, u, 0.0);
    for (int i = 0; i < kStateSize; ++i) sys.b(i, j) = dx[static_cast<size_t>(i)];
  }
  sys.curvature = Eigen::VectorXd::Zero(kStateSize);
  const State dk = derivative(State{}, {0, 0, 0, 0}, 1.0);
  for (int i = 0; i < kStateSize; ++i) sys.curvature(i) = dk[static_cast<size_t>(i)];
  return sys;
}

// The wheelsets' spin relaxes at the rate the model states, sum(r^2 f11) / (I V) from Kalker's
// C11 at the centred contacts: the fastest real eigenvalue of the finite-difference Jacobian at
// rest (an independent route to it: the full model's own derivatives).
TEST(HalfCar, SpinRelaxationRateIsTheSpinModesEigenvalue) {
  for (double speed : {8.0, 20.1168}) {
    Rig rig(speed);
    rig.setup.parameters.centreplate_breakout_n_m = 0;
    const HalfCarModel model(rig.setup, &rig.table, &rig.table, rig.alignment.get());
    const Eigen::VectorXcd eig = RestEigenvalues(model);
    double fastest = 0;
    for (const auto& e : eig) {
      if (std::abs(e.imag()) < 1e-6) fastest = std::min(fastest, e.real());
    }
    EXPECT_NEAR(-fastest / model.SpinRelaxationRatePerS(speed), 1.0, 0.05) << speed;
  }
}

// At 8 m/s the spin mode's rate is beyond RK4's stability at the 1 ms step; the run takes
// substeps within it, and on perfect track the wheelsets roll free of longitudinal creep (a
// step beyond it settled on a spurious spin with 6.5 kN of creep force on each wheel).
TEST(HalfCar, AtLowSpeedTheSpinSettlesFreeOfCreep) {
  Rig rig(8.0);
  DynamicsOptions options;
  options.simulated_time_s = 2.0;
  ASSERT_GT(options.time_step_s * rig.model->SpinRelaxationRatePerS(8.0), 2.785);
  DynamicsRun run(rig.model.get(), options);
  while (!run.done()) run.Step();
  for (const WheelContact& w : run.snapshot().wheels) EXPECT_LT(std::abs(w.fx_n), 1.0);
  EXPECT_LT(std::abs(run.state()[kBetaFDot]), 1e-5);
}

// At the thesis' speed and steps one substep is the step: its runs are unchanged.
TEST(HalfCar, TheThesisStepsNeedNoSubsteps) {
  Rig rig(20.1168);
  EXPECT_LT(1e-3 * rig.model->SpinRelaxationRatePerS(20.1168), 2.5);
  HalfCarSetup loaded = rig.setup;
  loaded.parameters = LoadedHopperCar();
  const HalfCarModel model(loaded, &rig.table, &rig.table, rig.alignment.get());
  EXPECT_LT(4e-4 * model.SpinRelaxationRatePerS(20.1168), 2.5);
}

// Steady curving on a large radius at balanced cant: the time-domain model, run round the curve
// until it settles, takes the steady state of the independent linear model above with the
// curve's forcing added (its offsets and yaws from the local tangents, the frame's turning in
// the creepages' yaw rate; as Wickens, Fundamentals of rail vehicle dynamics, ch. 6, writes
// steady curving), within 3 % in both wheelsets' lateral offsets and angles of attack (measured:
// 1 to 2.2 %, FASTSIM's departure from linearity at these creepages). Without
// centre-plate friction, whose Coulomb moment makes the steady state depend on the history.
TEST(HalfCar, SteadyCurvingIsTheLinearModels) {
  for (double radius : {5000.0, 8000.0}) {
    Rig rig(20.1168);
    rig.setup.parameters.centreplate_breakout_n_m = 0;
    const double kappa = 1 / radius, v = rig.setup.speed_m_per_s;
    const double g = units::kStandardGravity_m_per_s2;
    track::RouteSpec spec;
    spec.speed_m_per_s = v;
    spec.tread_friction = spec.flange_friction = rig.setup.friction_coefficient;
    const double cant = 1.5 * std::sin(std::atan(v * v * kappa / g));  // balanced
    spec.segments = {{.length_m = 20},
                     {.length_m = 1500,
                      .radius_m = radius,
                      .direction = track::CurveDirection::kLeft,
                      .cant_m = cant,
                      .transition_m = 100}};
    const track::Route route(spec);
    HalfCarModel model(rig.setup, &rig.table, &rig.table, rig.alignment.get(), &route);
    DynamicsOptions options;
    options.simulated_time_s = 60;
    DynamicsRun run(&model, options);
    while (!run.done()) run.Step();
    const Snapshot& s = run.snapshot();

    // The linear steady state: the positions and the spin rates that make every acceleration 0.
    const LinearSystem sys = LinearModel(rig);
    const int unknown[] = {kYT, kPsiT, kPsiW, kYC, kPhiC, kBetaFDot, kBetaRDot};
    const int equation[] = {kYTDot, kPsiTDot, kPsiWDot, kYCDot, kPhiCDot, kBetaFDot, kBetaRDot};
    Eigen::Matrix<double, 7, 7> m;
    Eigen::Matrix<double, 7, 1> rhs;
    for (int i = 0; i < 7; ++i) {
      for (int j = 0; j < 7; ++j) m(i, j) = sys.a(equation[i], unknown[j]);
      rhs(i) = -sys.curvature(equation[i]) * kappa;
    }
    const Eigen::Matrix<double, 7, 1> q = m.partialPivLu().solve(rhs);
    const double l = rig.setup.parameters.half_wheelbase_m;
    const double psi = q(1) + q(2);
    const double y_front = q(0) + l * q(1) - 0.5 * kappa * l * l;
    const double y_rear = q(0) - l * q(1) - 0.5 * kappa * l * l;
    EXPECT_NEAR(s.wheels[kLeftFront].y_rel_m / y_front, 1.0, 0.03) << radius;
    EXPECT_NEAR(s.wheels[kLeftRear].y_rel_m / y_rear, 1.0, 0.03) << radius;
    EXPECT_NEAR(s.angle_of_attack_front_rad / (psi - kappa * l), 1.0, 0.03) << radius;
    EXPECT_NEAR(s.angle_of_attack_rear_rad / (psi + kappa * l), 1.0, 0.03) << radius;
    EXPECT_LT(y_front, 0.0);  // out of the left curve
  }
}

// The Jacobian of the right-hand side and the independent linear model above have the same
// eigenvalues at 20, 45 and 80 mph: every one within 5 % (they differ by FASTSIM's creep forces
// against Kalker's linear theory, about 3 % at the static spin of the coned wheels), and the
// kinematic mode's damping ratio within 0.015.
TEST(HalfCar, JacobianAgreesWithAnIndependentLinearModel) {
  for (double mph : {20.0, 45.0, 80.0}) {
    Rig rig(units::MphToMetresPerSecond(mph));
    rig.setup.parameters.centreplate_breakout_n_m = 0;
    const HalfCarModel model(rig.setup, &rig.table, &rig.table, rig.alignment.get());
    const Eigen::VectorXcd jac = RestEigenvalues(model);
    const Eigen::VectorXcd lin =
        Eigen::EigenSolver<Eigen::MatrixXd>(LinearModel(rig).a, false).eigenvalues();
    std::vector<std::complex<double>> a(jac.begin(), jac.end()), b(lin.begin(), lin.end());
    // By imaginary part, with round-off (1e-9) counted as real: a zero eigenvalue of the
    // finite-difference Jacobian may come out at -1e-14 i.
    auto by_imag = [](const std::complex<double>& x, const std::complex<double>& y) {
      const double xi = std::abs(x.imag()) < 1e-9 ? 0.0 : x.imag();
      const double yi = std::abs(y.imag()) < 1e-9 ? 0.0 : y.imag();
      return xi != yi ? xi < yi : x.real() < y.real();
    };
    std::sort(a.begin(), a.end(), by_imag);
    std::sort(b.begin(), b.end(), by_imag);
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_LT(std::abs(a[i] - b[i]), 0.05 * std::abs(b[i]) + 1e-6)
          << mph << " mph: " << a[i] << " vs " << b[i];
    }
    const std::complex<double> ka = KinematicMode(jac), kb = KinematicMode(lin);
    EXPECT_NEAR(-ka.real() / std::abs(ka), -kb.real() / std::abs(kb), 0.015)
        << mph << " mph: " << ka << " vs " << kb;
    std::printf("%.0f mph kinematic mode: Jacobian %.4f%+.4fi, linear model %.4f%+.4fi\n", mph,
                ka.real(), ka.imag(), kb.real(), kb.imag());
  }
}

// The linear model's response of the front and rear wheelsets' shift relative to the rails to a
// unit harmonic alignment r(x) = exp(i W x): x = (i W V - A)^-1 B u with the front wheelset at
// x = V t + L and the rear one at V t - L.
std::array<std::complex<double>, 2> RelativeResponse(const Rig& rig, const LinearSystem& sys,
                                                     double wavenumber_rad_per_m) {
  const double v = rig.setup.speed_m_per_s, l = rig.setup.parameters.half_wheelbase_m;
  const std::complex<double> i(0, 1);
  const std::complex<double> rf = std::exp(i * wavenumber_rad_per_m * l), rr = 1.0 / rf;
  Eigen::VectorXcd u(4);
  u << rf, i * wavenumber_rad_per_m * rf, rr, i * wavenumber_rad_per_m * rr;
  const Eigen::MatrixXcd m =
      i * wavenumber_rad_per_m * v * Eigen::MatrixXcd::Identity(kStateSize, kStateSize) -
      sys.a.cast<std::complex<double>>();
  const Eigen::VectorXcd x = m.partialPivLu().solve(sys.b.cast<std::complex<double>>() * u);
  return {x(kYT) + l * x(kPsiT) - rf, x(kYT) - l * x(kPsiT) - rr};
}

// On a harmonic alignment (one component in a band 1 cm wide) the time-domain runs settle to the
// amplitude of relative motion the linear model predicts, below, at and above the kinematic
// wavelength (21 m at 45 mph): this checks how the alignment enters the right-hand side (the
// shift, the rails' direction and the roll rate relative to the rails), which the Jacobian at rest
// does not. Centre plate slipping freely, 0.5 mm of alignment, where the model is linear. Within
// 8 %: at the resonance the amplitude goes as 1/zeta, and FASTSIM's damping ratio is 4 % below
// Kalker's (the test above).
TEST(HalfCar, ResponseToAHarmonicAlignmentIsTheLinearModels) {
  for (double wavelength_m : {10.0, 21.0, 40.0}) {
    Rig rig(20.1168);
    rig.setup.parameters.centreplate_breakout_n_m = 0;
    track::AlignmentSpec spec;
    spec.min_wavelength_m = wavelength_m - 0.005;
    spec.max_wavelength_m = wavelength_m + 0.005;
    spec.components = 1;
    const double s = 2 * kPi / wavelength_m;
    const double df = 1 / spec.min_wavelength_m - 1 / spec.max_wavelength_m;
    spec.amplitude_multiplier =
        0.5e-3 / std::sqrt(2 * 2 * kPi * track::AlignmentPsd(track::ScaleFactorM(5), s) * df);
    const track::Alignment alignment(spec, -5.0, 20.1168 * 16 + 5);
    HalfCarModel model(rig.setup, &rig.table, &rig.table, &alignment);
    DynamicsOptions options;
    options.simulated_time_s = 16.0;
    DynamicsRun run(&model, options);
    double front = 0, rear = 0, rail = 0;
    while (!run.done()) {
      run.Step();
      if (run.time() < 8.0) continue;  // the start's transient has decayed by 1e-3
      front = std::max(front, std::abs(run.snapshot().wheels[kLeftFront].y_rel_m));
      rear = std::max(rear, std::abs(run.snapshot().wheels[kLeftRear].y_rel_m));
      rail = std::max(rail, std::abs(run.snapshot().alignment_front_m));
    }
    const auto h = RelativeResponse(rig, LinearModel(rig), s);
    EXPECT_NEAR(front / rail, std::abs(h[0]), 0.08 * std::abs(h[0])) << wavelength_m << " m";
    EXPECT_NEAR(rear / rail, std::abs(h[1]), 0.08 * std::abs(h[1])) << wavelength_m << " m";
    std::printf("%4.0f m: relative/alignment front %.3f (linear %.3f), rear %.3f (linear %.3f)\n",
                wavelength_m, front / rail, std::abs(h[0]), rear / rail, std::abs(h[1]));
  }
}

// The linear model's random response: the variance of the front wheelset's motion relative to
// the rails is the integral of |H(W)|^2 S(W) over the alignment's band (2-100 m, (3.19)), printed
// for docs/model.md at 45 and 80 mph for each class. With the centre plate stuck the truck cannot
// steer (its yaw is held to the car body, which does not yaw in the half car), so it cannot follow
// the rails: the relative motion is the alignment itself. Slipping freely, the truck follows the
// long waves, and its kinematic resonance amplifies those near 21 m (at 45 mph).
TEST(HalfCar, RandomResponseOfTheLinearModel) {
  auto rms_mm = [](const Rig& rig, const LinearSystem* sys, int fra_class) {
    constexpr int kBins = 4000;
    const double w_lo = 2 * kPi / 100, w_hi = 2 * kPi / 2, dw = (w_hi - w_lo) / kBins;
    double variance = 0;
    for (int k = 0; k < kBins; ++k) {
      const double w = w_lo + (k + 0.5) * dw;
      const double gain = sys == nullptr ? 1.0 : std::norm(RelativeResponse(rig, *sys, w)[0]);
      variance += gain * track::AlignmentPsd(track::ScaleFactorM(fra_class), w) * dw;
    }
    return 1e3 * std::sqrt(variance);
  };
  for (double mph : {45.0, 80.0}) {
    Rig free_plate(units::MphToMetresPerSecond(mph)), stuck(units::MphToMetresPerSecond(mph));
    free_plate.setup.parameters.centreplate_breakout_n_m = 0;
    const LinearSystem free_sys = LinearModel(free_plate), stuck_sys = LinearModel(stuck);
    for (int fra_class : {4, 5, 6}) {
      const double rail = rms_mm(stuck, nullptr, fra_class);
      const double slipping = rms_mm(free_plate, &free_sys, fra_class);
      const double held = rms_mm(stuck, &stuck_sys, fra_class);
      EXPECT_NEAR(held / rail, 1.0, 0.1) << mph << " mph, class " << fra_class;
      std::printf(
          "%.0f mph class %d: alignment rms %.2f mm; relative front rms %.2f mm (centre "
          "plate slipping), %.2f mm (stuck)\n",
          mph, fra_class, rail, slipping, held);
    }
    // The long waves are followed: at 100 m the relative motion is a small part of the alignment.
    EXPECT_LT(std::abs(RelativeResponse(free_plate, free_sys, 2 * kPi / 100)[0]), 0.1);
  }
}

// A regression check of a calibration, not a validation. The thesis (section 3.6): at 45 mph the
// empty car's wheelsets stay clear of flange contact (which starts at 7.36 mm, 0.29 in, itself the
// AAR 1:20 crest fitted to the thesis) and the motion is stable. That holds on track of the
// roughness the thesis' runs show, ALIGNMENT_SCALE_THESIS_RUNS: (3.19) read with S in
// in^2/(rad/ft), a reading chosen to match those runs (docs/model.md, "Track"); on the spectrum
// as printed it does not. Classes 4 and 5, three seeds each: no flange contact, at least 2 mm of
// clearance left, and no growth (the second half of the run moves no more than 1.5 times the
// first half's largest motion).
TEST(HalfCar, CalibrationRegressionAt45MphOnThesisRunsTrackTheEmptyCarStaysClearOfTheFlange) {
  for (int fra_class : {4, 5}) {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      Rig rig(20.1168, 1.0, fra_class, seed, track::AlignmentScale::kThesisRuns);
      const double onset = std::min(*rig.table.flange_contact_onset_left_m(),
                                    *rig.table.flange_contact_onset_right_m());
      DynamicsOptions options;
      options.simulated_time_s = 10.0;
      DynamicsRun run(rig.model.get(), options);
      double first = 0, second = 0;
      while (!run.done()) {
        run.Step();
        const double y = std::max(std::abs(run.snapshot().wheels[kLeftFront].y_rel_m),
                                  std::abs(run.snapshot().wheels[kLeftRear].y_rel_m));
        (run.time() < 5.0 ? first : second) = std::max(run.time() < 5.0 ? first : second, y);
      }
      const DynamicsSummary& sum = run.summary();
      ASSERT_EQ(sum.termination, Termination::kCompleted) << sum.reason;
      EXPECT_EQ(sum.flange_contact_time_fraction_front, 0.0) << fra_class << "/" << seed;
      EXPECT_EQ(sum.flange_contact_time_fraction_rear, 0.0) << fra_class << "/" << seed;
      EXPECT_LT(std::max(sum.max_abs_lateral_front_m, sum.max_abs_lateral_rear_m), onset - 2e-3)
          << fra_class << "/" << seed;
      EXPECT_LT(second, 1.5 * first) << fra_class << "/" << seed;
      std::printf("45 mph class %d seed %d: max %.2f mm (first half %.2f, second %.2f)\n",
                  fra_class, static_cast<int>(seed), 1e3 * sum.max_abs_lateral_front_m, 1e3 * first,
                  1e3 * second);
    }
  }
}

// A regression check of the thesis' statement as our set-up reproduces it, not a validation of
// the hunting speed. The thesis: at 80 mph the empty car hunts, a sustained limit cycle reaching
// the flange. Our hunting is subcritical (linear critical speed about 86 mph), so it shows only
// when disturbed: on perfect track, started 7 mm off centre (0.36 mm below the calibrated flange
// onset of 7.36 mm), the truck keeps swinging out to the onset, where the rolling radius
// difference rises steeply and bounds it, while at 45 mph the same start dies away. With the
// contact forces exact at any contact angle (the flange's normal and creep forces in the
// wheelset's roll equilibrium) and the roll rate in the creepages, that threshold lies between
// 84 and 86 mph, 4-6 mph above the thesis' 80 mph (docs/model.md, "Vehicle dynamics"): the test
// runs at 86 mph. It needs FASTSIM
// 30 x 30: this close to the threshold the creep forces must be converged, and 10 x 10
// overestimates them by up to 3 % in partial slip.
TEST(HalfCar, CalibrationRegressionAt86MphFromNearTheFlangeTheEmptyCarHuntsInALimitCycle) {
  auto last_seconds_peak = [](double mph, int grid) {
    Rig rig(units::MphToMetresPerSecond(mph));
    rig.setup.fastsim_nx = rig.setup.fastsim_ny = grid;
    HalfCarModel model(rig.setup, &rig.table, &rig.table, rig.alignment.get());
    DynamicsOptions options;
    options.simulated_time_s = 8.0;
    DynamicsRun run(&model, options);
    State x{};
    x[kYT] = 7e-3;
    run.SetInitialState(x);
    double peak = 0;
    while (!run.done()) {
      run.Step();
      if (run.time() > 5.0) peak = std::max(peak, std::abs(run.snapshot().wheels[0].y_rel_m));
    }
    EXPECT_EQ(run.summary().termination, Termination::kCompleted) << run.summary().reason;
    return peak;
  };
  Rig rig(units::MphToMetresPerSecond(86));
  const double onset =
      std::min(*rig.table.flange_contact_onset_left_m(), *rig.table.flange_contact_onset_right_m());
  const double hunting = last_seconds_peak(86, 30);
  EXPECT_GT(hunting, 7.0e-3);           // as it started: sustained
  EXPECT_NEAR(hunting, onset, 0.3e-3);  // out to the flange at every swing
  const double calm = last_seconds_peak(45, 10);
  EXPECT_LT(calm, 1.5e-3);
  std::printf("from 7 mm: 86 mph peak %.2f mm over 5-8 s (flange onset %.2f mm); 45 mph %.2f mm\n",
              1e3 * hunting, 1e3 * onset, 1e3 * calm);
}

// The same case and seed give bit-identical histories.
TEST(HalfCar, SameCaseAndSeedGiveIdenticalHistories) {
  auto history = [] {
    Rig rig(20.1168, 1.0, 5, 11);
    DynamicsOptions options;
    options.simulated_time_s = 2.0;
    DynamicsRun run(rig.model.get(), options);
    while (!run.done()) run.Step();
    return run.history().values;
  };
  const auto a = history();
  const auto b = history();
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
}

// The slider's non-smooth law must not make the results depend on the step more than the
// method allows: halving the step from 1 ms shrinks the difference to a reference run of
// 0.125 ms at least twice (measured 14 x), and the 1 ms run is already within 2 % of the
// reference's range of lateral motion. Below 0.5 ms the difference sits at a floor, about
// 2e-5 of the range, instead of shrinking on: the slider's Coulomb law and the creep forces'
// exact correction (piecewise linear in the creepages, sim/contact/exact_correction.h) make the
// right-hand side non-smooth. The floor is held to 5e-5 of the range.
TEST(HalfCar, StepRefinementConvergesDespiteTheSlider) {
  auto run_with = [](double dt) {
    Rig rig(20.1168, 1.0, 5, 3);
    DynamicsOptions options;
    options.time_step_s = dt;
    options.simulated_time_s = 3.0;
    options.history_interval_s = 0.01;
    DynamicsRun run(rig.model.get(), options);
    std::vector<double> y;
    while (!run.done()) {
      run.Step();
      if (std::abs(std::remainder(run.time(), 0.01)) < 1e-9) y.push_back(run.state()[kYT]);
    }
    return y;
  };
  const auto ref = run_with(1.25e-4);
  double range = 0;
  for (double v : ref) range = std::max(range, std::abs(v));
  double prev = std::numeric_limits<double>::infinity();
  for (double dt : {1e-3, 5e-4, 2.5e-4}) {
    const auto y = run_with(dt);
    ASSERT_EQ(y.size(), ref.size());
    double err = 0;
    for (size_t i = 0; i < y.size(); ++i) err = std::max(err, std::abs(y[i] - ref[i]));
    if (dt == 1e-3) {
      EXPECT_LT(err, 0.02 * range);
    } else {
      EXPECT_LT(err, std::max(0.5 * prev, 5e-5 * range)) << dt;
    }
    if (dt == 5e-4) {
      EXPECT_LT(err, 0.5 * prev);
    }
    prev = err;
  }
}

// The alignment's sample PSD matches (3.19) within 20% in band (averaged over realisations) and
// its variance matches the PSD's integral over the band.
TEST(Alignment, SpectrumAndVarianceMatchTheModel) {
  const double length = 2048.0, step = 0.25;
  const int n = static_cast<int>(length / step);
  const double a = track::ScaleFactorM(5);
  // Variance: integral of S over the band.
  track::AlignmentSpec spec;
  spec.fra_class = 5;
  spec.run_in_m = 0;
  spec.components = 2000;
  double variance_model = 0;
  const double w_lo = 2 * kPi / spec.max_wavelength_m, w_hi = 2 * kPi / spec.min_wavelength_m;
  for (int k = 0; k < 100000; ++k) {
    const double w = w_lo + (k + 0.5) * (w_hi - w_lo) / 100000;
    variance_model += track::AlignmentPsd(a, w) * (w_hi - w_lo) / 100000;
  }
  double variance_sample = 0;
  // Periodogram at one band of wavelengths 10-20 m, averaged over 16 seeds.
  double psd_sample = 0;
  const int seeds = 16;
  for (int seed = 1; seed <= seeds; ++seed) {
    spec.seed = static_cast<std::uint64_t>(seed);
    const track::Alignment al(spec, 0.0, length, step);
    std::vector<double> r(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) r[static_cast<size_t>(i)] = al.LateralM(i * step);
    double mean = 0;
    for (double v : r) mean += v / n;
    for (double v : r) variance_sample += (v - mean) * (v - mean) / n / seeds;
    // One-sided periodogram in W: S(W) = (step^2 / (pi L)) |sum r e^{-i W s}|^2.
    double band = 0;
    int bins = 0;
    for (int k = 1; k < n / 2; ++k) {
      const double w = 2 * kPi * k / length;
      if (w < 2 * kPi / 20.0 || w > 2 * kPi / 10.0) continue;
      double re = 0, im = 0;
      for (int i = 0; i < n; ++i) {
        re += r[static_cast<size_t>(i)] * std::cos(w * i * step);
        im -= r[static_cast<size_t>(i)] * std::sin(w * i * step);
      }
      band += step * step / (kPi * length) * (re * re + im * im) / track::AlignmentPsd(a, w);
      ++bins;
    }
    psd_sample += band / bins / seeds;
  }
  EXPECT_NEAR(psd_sample, 1.0, 0.2);
  EXPECT_NEAR(std::sqrt(variance_sample / variance_model), 1.0, 0.2);
}

// The thesis' runs' reading of (3.19) (S in in^2/(rad/ft), docs/model.md) is the printed one with
// 1/144 of the variance: the same seed gives the same track at 1/12 of the amplitude.
TEST(Alignment, ThesisRunsScaleIsATwelfthOfThePrintedAmplitude) {
  for (int fra_class : {4, 5, 6}) {
    EXPECT_NEAR(144 * track::ScaleFactorM(fra_class, track::AlignmentScale::kThesisRuns),
                track::ScaleFactorM(fra_class), 1e-15);
  }
  track::AlignmentSpec spec;
  const track::Alignment printed(spec, -5, 200);
  spec.scale = track::AlignmentScale::kThesisRuns;
  const track::Alignment runs(spec, -5, 200);
  for (double s : {25.0, 77.7, 150.0}) {
    EXPECT_NEAR(12 * runs.LateralM(s), printed.LateralM(s), 1e-12) << s;
    EXPECT_NEAR(12 * runs.Slope(s), printed.Slope(s), 1e-12) << s;
  }
}

// Same seed, same track; another seed, another track; the run-in starts from zero.
TEST(Alignment, SeededAndRunIn) {
  track::AlignmentSpec spec;
  spec.seed = 42;
  const track::Alignment a(spec, -5, 100), b(spec, -5, 100);
  spec.seed = 43;
  const track::Alignment c(spec, -5, 100);
  EXPECT_EQ(a.LateralM(55.5), b.LateralM(55.5));
  EXPECT_NE(a.LateralM(55.5), c.LateralM(55.5));
  EXPECT_EQ(a.LateralM(0.0), 0.0);
  EXPECT_EQ(a.LateralM(-3.0), 0.0);
  // The slope is the derivative of the lateral position.
  const double h = 1e-4;
  EXPECT_NEAR(a.Slope(60.0), (a.LateralM(60.0 + h) - a.LateralM(60.0 - h)) / (2 * h), 1e-6);
}

}  // namespace
}  // namespace wheelwear::vehicle
