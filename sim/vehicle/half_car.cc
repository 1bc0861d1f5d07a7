#include "sim/vehicle/half_car.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "sim/contact/hertz.h"
#include "sim/contact/kalker.h"
#include "sim/core/units.h"
#include "sim/vehicle/wheel_rail_forces.h"

namespace wheelwear::vehicle {
namespace {
constexpr double kFrictionBlendRad = 10.0 * std::numbers::pi / 180.0;
}  // namespace

using units::PoundFeetToNewtonMetres;
using units::PoundsPerFootToNewtonsPerMetre;
using units::SlugFeetSquaredToKilogramMetresSquared;
using units::SlugsToKilograms;

HalfCarParameters EmptyHopperCar() {
  HalfCarParameters p{};
  p.wheelset_mass_kg = SlugsToKilograms(76.6);
  p.sideframe_mass_kg = SlugsToKilograms(24.0);
  p.bolster_mass_kg = SlugsToKilograms(36.1);
  p.carbody_mass_kg = SlugsToKilograms(1102.0);
  p.wheelset_spin_inertia_kg_m2 = SlugFeetSquaredToKilogramMetresSquared(53.1);
  p.wheelset_yaw_inertia_kg_m2 = SlugFeetSquaredToKilogramMetresSquared(448.5);
  p.sideframe_yaw_inertia_kg_m2 = SlugFeetSquaredToKilogramMetresSquared(77.6);
  p.bolster_roll_inertia_kg_m2 = SlugFeetSquaredToKilogramMetresSquared(178.6);
  p.bolster_yaw_inertia_kg_m2 = SlugFeetSquaredToKilogramMetresSquared(178.6);
  p.carbody_roll_inertia_kg_m2 = SlugFeetSquaredToKilogramMetresSquared(13000.0);
  p.lateral_stiffness_n_per_m = PoundsPerFootToNewtonsPerMetre(0.61930e5);
  p.vertical_stiffness_n_per_m = PoundsPerFootToNewtonsPerMetre(0.25715e6);
  // Fig. 20 gives the yaw (warp) stiffness in lb-ft/rad, the nomenclature in lb/rad: a moment
  // per angle, so lb-ft/rad.
  p.warp_stiffness_n_m_per_rad = PoundFeetToNewtonMetres(0.37290e7);
  p.centreplate_stiffness_n_m_per_rad = PoundFeetToNewtonMetres(0.5e8);
  p.centreplate_breakout_n_m = PoundFeetToNewtonMetres(606.0);
  p.lateral_damping_n_s_per_m = PoundsPerFootToNewtonsPerMetre(0.43248e5);
  p.vertical_damping_n_s_per_m = PoundsPerFootToNewtonsPerMetre(0.40803e5);
  p.warp_damping_n_m_s_per_rad = PoundFeetToNewtonMetres(0.80854e5);
  p.centreplate_damping_n_m_s_per_rad = PoundFeetToNewtonMetres(0.12280e5);
  p.h1_m = units::FeetToMetres(2.994);
  p.h2_m = units::FeetToMetres(2.994);
  p.half_wheelbase_m = units::FeetToMetres(2.833);
  p.half_sideframe_spacing_m = units::FeetToMetres(3.250);
  p.half_truck_centre_spacing_m = units::FeetToMetres(20.0);
  return p;
}

HalfCarParameters LoadedHopperCar() {
  HalfCarParameters p = EmptyHopperCar();
  // 160,000 lb of lading (docs/model.md) in the car body: a block 10 ft wide and 10 ft high whose
  // c.g. lies 4.32 ft above the empty body's, which raises the loaded body's c.g. by 3.54 ft (to
  // about 95 in above the rails, typical of a loaded hopper).
  const double lading_kg = units::PoundsForceToNewtons(160000.0) / units::kStandardGravity_m_per_s2;
  const double empty_kg = p.carbody_mass_kg;
  const double rise_m = units::FeetToMetres(4.32);
  const double total_kg = empty_kg + lading_kg;
  const double shift_m = lading_kg * rise_m / total_kg;  // of the body's c.g.
  const double block_m = units::FeetToMetres(10.0);
  const double lading_own = lading_kg * (block_m * block_m + block_m * block_m) / 12.0;
  p.carbody_roll_inertia_kg_m2 = p.carbody_roll_inertia_kg_m2 + empty_kg * shift_m * shift_m +
                                 lading_own + lading_kg * (rise_m - shift_m) * (rise_m - shift_m);
  p.carbody_mass_kg = total_kg;
  p.h1_m += shift_m;
  p.h2_m += shift_m;
  return p;
}

double WheelsetLoadN(const HalfCarParameters& p, double g) {
  return 0.5 * g *
         (0.5 * p.carbody_mass_kg + p.bolster_mass_kg + 2 * p.sideframe_mass_kg +
          2 * p.wheelset_mass_kg);
}

const char* WheelName(int wheel) {
  static const char* const kNames[] = {"LF", "RF", "LR", "RR"};
  return wheel >= 0 && wheel < 4 ? kNames[wheel] : "?";
}

HalfCarModel::HalfCarModel(const HalfCarSetup& setup, const geometry::ContactTable* front,
                           const geometry::ContactTable* rear, const track::Alignment* alignment,
                           const track::Route* route)
    : setup_(setup),
      tables_{front, rear},
      alignment_(alignment),
      route_(route),
      fastsim_(setup.fastsim_nx, setup.fastsim_ny),
      wheelset_load_n_(WheelsetLoadN(setup.parameters)) {
  // The non-Hertzian patch's strips, sized once: Derivative allocates nothing.
  const auto strips = static_cast<size_t>(setup.fastsim_ny);
  strips_.y_m.resize(strips);
  strips_.half_length_m.resize(strips);
  strips_.peak_pressure_pa.resize(strips);
  const HalfCarParameters& p = setup_.parameters;
  const double l = p.half_wheelbase_m, d = p.half_sideframe_spacing_m, h2 = p.h2_m;
  m_t_ = 2 * p.wheelset_mass_kg + 2 * p.sideframe_mass_kg;  // (C.67)
  i_tt_ = 2 * p.wheelset_mass_kg * l * l + 2 * p.wheelset_yaw_inertia_kg_m2 +
          2 * p.sideframe_yaw_inertia_kg_m2 + p.bolster_yaw_inertia_kg_m2;  // (C.68)
  i_tw_ = 2 * p.wheelset_yaw_inertia_kg_m2 + p.bolster_yaw_inertia_kg_m2;   // (C.69)
  i_ww_ = 2 * p.sideframe_mass_kg * d * d + 2 * p.wheelset_yaw_inertia_kg_m2 +
          p.bolster_yaw_inertia_kg_m2;                  // (C.70)
  m_bc_ = p.bolster_mass_kg + 0.5 * p.carbody_mass_kg;  // (C.73)
  i_cc_ = p.bolster_mass_kg * h2 * h2 + p.bolster_roll_inertia_kg_m2 +
          0.5 * p.carbody_roll_inertia_kg_m2;  // (C.74)
  mbh2_ = p.bolster_mass_kg * h2;
  SetTables(front, rear);
}

HalfCarModel::HalfCarModel(const HalfCarSetup& setup, const geometry::ContactTable* front,
                           const geometry::ContactTable* rear, const track::Alignment* alignment)
    : HalfCarModel(setup, front, rear, alignment, nullptr) {
  // Past its end a route runs on as its last segment: one metre of tangent is tangent for ever.
  own_route_ = std::make_shared<const track::Route>(
      track::TangentRoute(1.0, setup.speed_m_per_s, setup.friction_coefficient));
  route_ = own_route_.get();
}

void HalfCarModel::SetTables(const geometry::ContactTable* front,
                             const geometry::ContactTable* rear) {
  tables_[0] = front;
  tables_[1] = rear;
  Centre();
}

void HalfCarModel::Centre() {
  spin_relaxation_m_per_s2_ = 0;
  for (int i = 0; i < 2; ++i) {
    const geometry::GeometryLookup g = LookupAt(i, 0.0, 0.0);  // centred where the run starts
    r0_[i] = 0.5 * (g.left.single.rolling_radius_m + g.right.single.rolling_radius_m);
    double sum = 0;
    for (const geometry::SideLookup* side : {&g.left, &g.right}) {
      const geometry::PatchLookup& c = side->single;
      const double r = c.rolling_radius_m;
      const contact::HertzResult h = contact::CalcWheelRailHertz(
          r, c.contact_angle_rad, c.wheel_radius_m, c.rail_radius_m, 0.5 * wheelset_load_n_,
          setup_.material.youngs_modulus_pa, setup_.material.poisson_ratio);
      if (!h.ok()) continue;
      const double c11 =
          contact::CalcKalkerCoefficients(h.patch.a_m / h.patch.b_m, setup_.material.poisson_ratio)
              .c11;
      sum += r * r * setup_.material.shear_modulus_pa() * h.patch.a_m * h.patch.b_m * c11;
    }
    spin_relaxation_m_per_s2_ =
        std::max(spin_relaxation_m_per_s2_, sum / setup_.parameters.wheelset_spin_inertia_kg_m2);
  }
}

contact::HertzResult HalfCarModel::PatchHertz(const geometry::PatchLookup& p, double normal_force_n,
                                              bool* conformal) const {
  return vehicle::PatchHertz(p.rolling_radius_m, p.contact_angle_rad, p.wheel_radius_m,
                             p.rail_radius_m, normal_force_n, setup_.material.youngs_modulus_pa,
                             setup_.material.poisson_ratio, conformal);
}

void HalfCarModel::EvaluateWheel(const geometry::PatchLookup& p, double normal_force_n,
                                 const UnitPatch* unit, WheelContact* c) const {
  c->normal_force_n = normal_force_n;
  c->kp_a = c->kp_b = nullptr;
  if (!(normal_force_n > 0)) {  // the wheel has lifted: no contact, no force
    c->fx_n = c->fy_n = c->mz_n_m = c->a_m = c->b_m = 0;
    return;
  }
  contact::FastsimInput in;
  in.normal_force_n = normal_force_n;
  in.friction_coefficient = c->friction_coefficient;
  in.creep_x = c->creep_x;
  in.creep_y = c->creep_y;
  in.spin_per_m = c->spin_per_m;
  in.shear_modulus_pa = setup_.material.shear_modulus_pa();
  in.poisson_ratio = setup_.material.poisson_ratio;
  in.correction = setup_.fastsim_correction;
  contact::FastsimTotals t;
  if (setup_.non_hertz && p.kp_a != nullptr) {
    // The rows' non-Hertzian patches blended and scaled to the load (docs/model.md,
    // "Non-Hertzian patches"), FASTSIM strip by strip.
    contact::BlendStripPatches(*p.kp_a, *p.kp_b, p.kp_t, normal_force_n, fastsim_.ny(), &strips_);
    c->kp_a = p.kp_a;
    c->kp_b = p.kp_b;
    c->kp_t = p.kp_t;
    c->a_m = strips_.equivalent_a_m;
    c->b_m = strips_.equivalent_b_m;
    c->conformal = false;
    contact::StripPatchInput on = contact::OnPatch(in, strips_);
    on.rolling_rate_per_m = 1.0 / p.rolling_radius_m;  // Omega / V to within the creepage
    t = fastsim_.CalcTotals(on);
  } else {
    if (unit != nullptr) {
      // Hertz's semi-axes grow as N^(1/3) at fixed curvatures, and their ratio (conformity) not.
      const double scale = std::cbrt(normal_force_n);
      c->a_m = unit->hertz.patch.a_m * scale;
      c->b_m = unit->hertz.patch.b_m * scale;
      c->conformal = unit->conformal;
    } else {
      const contact::HertzResult h = PatchHertz(p, normal_force_n, &c->conformal);
      c->a_m = h.patch.a_m;
      c->b_m = h.patch.b_m;
    }
    if (setup_.non_hertz) c->conformal = true;  // no non-Hertzian patch here: Hertz, flagged
    in.a_m = c->a_m;
    in.b_m = c->b_m;
    t = fastsim_.CalcTotals(in);
  }
  c->fx_n = t.fx_n;
  c->fy_n = t.fy_n;
  c->mz_n_m = t.mz_n_m;
}

void HalfCarModel::SetGaugeTables(const geometry::GaugeTables* front,
                                  const geometry::GaugeTables* rear, double rail_gauge_m) {
  gauge_tables_[0] = front;
  gauge_tables_[1] = rear;
  rail_gauge_m_ = rail_gauge_m;
  Centre();
}

geometry::GeometryLookup HalfCarModel::LookupAt(int wheelset, double y_rel_m, double s_m) const {
  return gauge_tables_[wheelset] != nullptr ? gauge_tables_[wheelset]->Lookup(y_rel_m, GaugeM(s_m))
                                            : tables_[wheelset]->Lookup(y_rel_m);
}

double HalfCarModel::TableReachM(int wheelset, double truck_s_m) const {
  const geometry::GaugeTables* g = gauge_tables_[wheelset];
  if (g == nullptr) return -tables_[wheelset]->y_min_m();
  const double s_m = truck_s_m + (wheelset == 0 ? 1.0 : -1.0) * setup_.parameters.half_wheelbase_m;
  return g->ReachM(GaugeM(s_m));
}

double HalfCarModel::GaugeM(double s_m) const {
  return alignment_->has_gauge() ? alignment_->GaugeM(s_m)
                                 : rail_gauge_m_ + route_->GaugeWideningM(s_m);
}

double HalfCarModel::CantM(double s_m) const {
  return alignment_->has_cant() ? alignment_->CantM(s_m) : route_->CantM(s_m);
}

double HalfCarModel::CantRollRad(double s_m) const {
  return alignment_->has_cant() ? route_->RollOfCantRad(alignment_->CantM(s_m))
                                : route_->CantRollRad(s_m);
}

double HalfCarModel::PlaneAcceleration(double kappa, double phi, double v) {
  // In the track plane, rolled by phi: gravity's component -g sin(phi), the centripetal
  // acceleration's V^2 kappa cos(phi) taken away (the frame follows the curve).
  return -units::kStandardGravity_m_per_s2 * std::sin(phi) - v * v * kappa * std::cos(phi);
}

double HalfCarModel::BodyYawRad(double s_m) const {
  // The chord's direction is the mean of the headings at its ends (exact on a circle).
  const double behind = s_m - 2 * setup_.parameters.half_truck_centre_spacing_m;
  return 0.5 * (route_->HeadingRad(behind) - route_->HeadingRad(s_m));
}

HalfCarModel::Wheelset HalfCarModel::WheelsetForces(int index, const Kinematics& km,
                                                    Snapshot* snapshot) const {
  const double v = km.speed_m_per_s;
  const double r0 = r0_[index];
  const double y_rail = alignment_->LateralM(km.s_m);
  const double rail_slope = alignment_->Slope(km.s_m);
  const double y_rel = km.lateral_m - y_rail;
  const double y_dot_rel = km.lateral_rate_m_per_s - v * rail_slope;
  const double psi_rel = km.yaw_rad - rail_slope;  // yaw relative to the rails' direction
  const geometry::GeometryLookup g = LookupAt(index, y_rel, km.s_m);
  const double phi = g.roll_rad;
  const double phi_dot = g.roll_slope * y_dot_rel;

  // The route's tread friction up to 5 deg below the flange contact angle, its flange friction
  // from 5 deg above, linear between (a step would be a kink in the forces the integrator sees).
  const double mu_tread = route_->TreadFriction(km.s_m), mu_flange = route_->FlangeFriction(km.s_m);
  WheelsetMotion motion;
  motion.speed_m_per_s = v;
  motion.nominal_radius_m = r0;
  motion.lateral_velocity_m_per_s = y_dot_rel;
  motion.roll_rate_rad_per_s = phi_dot;
  motion.yaw_rate_rad_per_s = km.yaw_rate_rad_per_s;
  motion.spin_perturbation_rad_per_s = km.beta_dot;
  // Every patch of both wheels (docs/model.md, "Several patches per wheel"): its frame, and its
  // creepages as the rigid slip of the wheel on the rail, exact at any contact angle
  // (wheel_rail_forces.h), in the rails' direction: on misaligned track the rates are relative
  // to the rails and the yaw is psi_rel.
  constexpr int kMax = geometry::kMaxPatches;
  struct Side {
    const geometry::SideLookup* lookup = nullptr;
    bool left = false;
    int n = 0;
    std::array<WheelContact, kMax> c;
    std::array<PatchLoad, kMax> load;
    std::array<double, kMax> n_n{};
    std::array<const geometry::PatchLookup*, kMax> patch{};
    std::array<UnitPatch, kMax> unit;  // with several patches
    const UnitPatch* unit_or_null(size_t i) const { return n > 1 ? &unit[i] : nullptr; }
  };
  std::array<Side, 2> sides;
  sides[0].lookup = &g.left;
  sides[0].left = true;
  sides[1].lookup = &g.right;
  sides[1].left = false;
  for (Side& side : sides) {
    const bool single = setup_.max_patches_per_wheel <= 1;
    side.n = single ? 1 : std::min(side.lookup->count, setup_.max_patches_per_wheel);
    for (int k = 0; k < side.n; ++k) {
      side.patch[static_cast<size_t>(k)] =
          single ? &side.lookup->single : &side.lookup->patches[static_cast<size_t>(k)];
      const geometry::PatchLookup& p = *side.patch[static_cast<size_t>(k)];
      WheelContact& c = side.c[static_cast<size_t>(k)];
      PatchLoad& pl = side.load[static_cast<size_t>(k)];
      c.y_rel_m = y_rel;
      c.wheel_y_m = p.wheel_y_m;
      c.rolling_radius_m = p.rolling_radius_m;
      c.contact_angle_rad = p.contact_angle_rad;
      c.gap_m = p.gap_m;
      c.flange_contact = c.contact_angle_rad >= setup_.flange_contact_angle_rad;
      const double blend = std::clamp(
          (c.contact_angle_rad - setup_.flange_contact_angle_rad) / kFrictionBlendRad + 0.5, 0.0,
          1.0);
      c.friction_coefficient = mu_tread + (mu_flange - mu_tread) * blend;
      pl.frame = MakeContactFrame({side.left, p.arm_m, p.rolling_radius_m, p.contact_angle_rad},
                                  phi, psi_rel);
      const Creepages k_c = ExactCreepages(pl.frame, motion);
      c.creep_x = k_c.longitudinal;
      c.creep_y = k_c.lateral;
      c.spin_per_m = k_c.spin_per_m;
      pl.gap_m = p.gap_m;
      pl.ridge_m = p.ridge_m;
      if (side.n > 1) {  // the elastic approach shares the wheel's load: Hertz at 1 N, once
        UnitPatch& u = side.unit[static_cast<size_t>(k)];
        u.hertz = PatchHertz(p, 1.0, &u.conformal);
        pl.compliance_m_per_n23 = u.hertz.patch.approach_m;
        if (setup_.non_hertz && p.kp_a != nullptr) {
          // The non-Hertzian patch's own: its approach at the reference load over its N^(2/3).
          auto c23 = [](const contact::KikPiotrowskiResult& r) {
            return r.approach_m / std::cbrt(r.normal_force_n * r.normal_force_n);
          };
          pl.compliance_m_per_n23 = c23(*p.kp_a) + (c23(*p.kp_b) - c23(*p.kp_a)) * p.kp_t;
        }
      }
    }
  }

  // Normal loads: the wheelset's vertical and roll equilibrium with the contacts' full forces.
  // The creep forces depend on the loads: FASTSIM at the loads of the normal forces alone, then
  // the equilibrium with each contact's forces in proportion to its load, the forces carried to
  // the new loads in that proportion. That is exact in full slip (F = mu N) and within a third of
  // the load's change in partial slip (F ~ N^(2/3)). A second FASTSIM at the new loads would
  // compound FASTSIM's cell-by-cell kinks and spoil the integrator's convergence with the step
  // (StepRefinementConvergesDespiteTheSlider), at twice the cost.
  const double w = km.vertical_load_n;
  const double m = km.roll_moment_n_m;
  auto equilibrium = [&]() {
    EquilibriumPatchLoads(sides[0].load.data(), sides[0].n, sides[1].load.data(), sides[1].n, w, m,
                          sides[0].n_n.data(), sides[1].n_n.data());
  };
  equilibrium();
  for (Side& side : sides) {
    for (int k = 0; k < side.n; ++k) {
      const auto i = static_cast<size_t>(k);
      EvaluateWheel(*side.patch[i], side.n_n[i], side.unit_or_null(i), &side.c[i]);
      const WheelContact& c = side.c[i];
      if (c.normal_force_n > 0) {
        const double per = 1.0 / c.normal_force_n;
        side.load[i].per_newton = {1.0, c.fx_n * per, c.fy_n * per, c.mz_n_m * per};
      }
    }
  }
  equilibrium();
  Wrench total;
  for (Side& side : sides) {
    for (int k = 0; k < side.n; ++k) {
      const auto i = static_cast<size_t>(k);
      WheelContact* c = &side.c[i];
      const double n = side.n_n[i];
      if (!(c->normal_force_n > 0)) {
        EvaluateWheel(*side.patch[i], n, side.unit_or_null(i), c);  // touching down: afresh
      } else {
        const double f = n / c->normal_force_n;
        c->normal_force_n = n;
        c->fx_n *= f;
        c->fy_n *= f;
        c->mz_n_m *= f;
        // Hertz's semi-axes grow as N^(1/3) at fixed curvatures: the patch the wear model uses.
        const double patch = std::cbrt(f);
        c->a_m *= patch;
        c->b_m *= patch;
      }
      // The wheelset's lateral force, yaw moment and spin-perturbation torque (A.50): the
      // contacts' forces and moments projected exactly (docs/model.md, "Contact at any angle").
      const Wrench cw =
          ContactWrench(side.load[i].frame, {c->normal_force_n, c->fx_n, c->fy_n, c->mz_n_m});
      total.force_n += cw.force_n;
      total.moment_n_m += cw.moment_n_m;
    }
  }
  Wheelset out{};
  out.lateral_force_n = total.force_n.y();
  out.yaw_moment_n_m = total.moment_n_m.z();
  out.spin_moment_n_m = total.moment_n_m.dot(AxleDirection(phi, psi_rel));
  out.roll_rad = phi;
  out.roll_rate_rad_per_s = phi_dot;
  if (snapshot != nullptr) {
    for (const Side& side : sides) {
      const auto wheel = static_cast<size_t>(2 * index + (side.left ? 0 : 1));
      snapshot->wheels[wheel] = side.c[0];
      for (int k = 1; k < side.n; ++k) {
        snapshot->more_patches[wheel][static_cast<size_t>(k - 1)] = side.c[static_cast<size_t>(k)];
      }
      snapshot->patch_count[wheel] = side.n;
      // One patch a wheel is the model chosen; fewer than the table's, patches left out.
      snapshot->dropped_patches[wheel] = setup_.max_patches_per_wheel <= 1
                                             ? 0
                                             : side.lookup->dropped + side.lookup->count - side.n;
    }
    (index == 0 ? snapshot->alignment_front_m : snapshot->alignment_rear_m) = y_rail;
    (index == 0 ? snapshot->roll_front_rad : snapshot->roll_rear_rad) = phi;
    (index == 0 ? snapshot->angle_of_attack_front_rad : snapshot->angle_of_attack_rear_rad) =
        psi_rel;
  }
  return out;
}

void HalfCarModel::Derivative(const State& x, double t, State* dxdt, Snapshot* snapshot) const {
  const HalfCarParameters& p = setup_.parameters;
  const double l = p.half_wheelbase_m, d = p.half_sideframe_spacing_m, h2 = p.h2_m;
  // The truck centre's place on the route; the states are in its track-following frame: lateral
  // from the track's centre line, yaw from its tangent (docs/model.md, "Curves and routes").
  const track::Route::Motion motion = route_->MotionAt(t);
  const double v = motion.speed_m_per_s;
  const double s_t = motion.distance_m;
  const double heading_t = route_->HeadingRad(s_t);
  const double kappa_t = route_->CurvaturePerM(s_t);
  const double phi_t = CantRollRad(s_t);
  const double track_turn_rate = v * kappa_t;
  const double a_t = PlaneAcceleration(kappa_t, phi_t, v);
  const double gravity_normal =
      std::cos(phi_t) - v * v * kappa_t * std::sin(phi_t) / units::kStandardGravity_m_per_s2;
  const double psi = x[kPsiT] + x[kPsiW];
  const double psi_dot = x[kPsiTDot] + x[kPsiWDot];
  // Quasi-static load transfer: the half car body's and the bolster's share of the in-plane
  // acceleration, acting at their heights above the wheelsets' centre line, rolls each wheelset
  // by -h F_y (zero on tangent track).
  const double roll_moment =
      -0.5 * a_t * (0.5 * p.carbody_mass_kg * p.h1_m + p.bolster_mass_kg * (p.h1_m - h2));
  double a_w[2];
  Wheelset ws[2];
  double roll_avg = 0, roll_rate_avg = 0;
  for (int i = 0; i < 2; ++i) {
    const double e = i == 0 ? 1.0 : -1.0;
    Kinematics k{};
    k.s_m = s_t + e * l;
    // The track turns by d_theta between the truck centre and the wheelset, and its centre line
    // there lies d_theta * (e l) / 2 to the side of the truck's tangent (exact on a circle).
    const double d_theta = route_->HeadingRad(k.s_m) - heading_t;
    k.speed_m_per_s = v;
    k.lateral_m = x[kYT] + e * l * x[kPsiT] - 0.5 * d_theta * e * l;  // (C.3)
    k.lateral_rate_m_per_s = x[kYTDot] + e * l * x[kPsiTDot];
    k.yaw_rad = psi - d_theta;
    k.yaw_rate_rad_per_s = psi_dot + track_turn_rate;
    k.beta_dot = x[i == 0 ? kBetaFDot : kBetaRDot];
    k.vertical_load_n = wheelset_load_n_ * gravity_normal;
    k.roll_moment_n_m = roll_moment;
    ws[i] = WheelsetForces(i, k, snapshot);
    a_w[i] = PlaneAcceleration(k.s_m, v);
    // Average wheelset roll and its rate, for the car body's vertical springs (C.20, C.32).
    roll_avg += 0.5 * ws[i].roll_rad;
    roll_rate_avg += 0.5 * ws[i].roll_rate_rad_per_s;
  }
  Wheelset f = ws[0], r = ws[1];
  // The in-plane accelerations as forces on the wheelsets, the side frames (at the truck
  // centre) and, below, the car body and bolster.
  f.lateral_force_n += p.wheelset_mass_kg * a_w[0];
  r.lateral_force_n += p.wheelset_mass_kg * a_w[1];
  // The centre-plate slider (3.12)-(3.17) as a play operator on theta, the truck's yaw relative
  // to the car body.
  const double body_yaw = BodyYawRad(s_t);
  const double body_yaw_rate =
      0.5 * v *
      (route_->CurvaturePerM(s_t - 2 * p.half_truck_centre_spacing_m) - route_->CurvaturePerM(s_t));
  const double theta = psi - body_yaw;
  const double theta_dot = psi_dot - body_yaw_rate;
  const double play = p.centreplate_breakout_n_m / p.centreplate_stiffness_n_m_per_rad;
  const double alpha = std::clamp(slider_, theta - play, theta + play);
  const double m_fc = p.centreplate_stiffness_n_m_per_rad * (alpha - theta);  // (3.17)

  // Generalised forces (C.42)-(C.46).
  const double q_yt = f.lateral_force_n + r.lateral_force_n + 2 * p.sideframe_mass_kg * a_t;
  const double q_psit =
      (f.lateral_force_n - r.lateral_force_n) * l + f.yaw_moment_n_m + r.yaw_moment_n_m + m_fc;
  const double q_psiw = f.yaw_moment_n_m + r.yaw_moment_n_m + m_fc;

  // Suspension between the truck and the bolster/car body (C.19, C.31).
  const double stretch = x[kYT] - h2 * x[kPhiC] - x[kYC];
  const double stretch_dot = x[kYTDot] - h2 * x[kPhiCDot] - x[kYCDot];
  const double f_susp =
      2 * p.lateral_damping_n_s_per_m * stretch_dot + 2 * p.lateral_stiffness_n_per_m * stretch;

  // Truck lateral (C.62).
  const double yt_dd = (q_yt - f_susp) / m_t_;
  // Truck yaw and warp (C.63)-(C.64), with K_CPsi replaced by the slider (3.18).
  const double rhs_t = q_psit - p.centreplate_damping_n_m_s_per_rad * theta_dot;
  const double rhs_w = q_psiw - p.centreplate_damping_n_m_s_per_rad * theta_dot -
                       p.warp_damping_n_m_s_per_rad * x[kPsiWDot] -
                       p.warp_stiffness_n_m_per_rad * x[kPsiW];
  const double det1 = i_tt_ * i_ww_ - i_tw_ * i_tw_;  // (3.43)
  const double psit_dd = (rhs_t * i_ww_ - rhs_w * i_tw_) / det1;
  const double psiw_dd = (rhs_w * i_tt_ - rhs_t * i_tw_) / det1;
  // Car body lateral and roll (C.65)-(C.66); the roll damping acts on the roll rates
  // (docs/model.md on 3.32/C.81).
  const double dd2 = 2 * d * d;
  const double s1 = f_susp + m_bc_ * a_t;
  const double s2 = h2 * f_susp + mbh2_ * a_t -
                    dd2 * p.vertical_damping_n_s_per_m * (x[kPhiCDot] - roll_rate_avg) -
                    dd2 * p.vertical_stiffness_n_per_m * (x[kPhiC] - roll_avg);
  const double det2 = m_bc_ * i_cc_ - mbh2_ * mbh2_;  // (3.44)
  const double yc_dd = (s1 * i_cc_ - s2 * mbh2_) / det2;
  const double phic_dd = (s2 * m_bc_ - s1 * mbh2_) / det2;

  (*dxdt)[kYT] = x[kYTDot];
  (*dxdt)[kPsiT] = x[kPsiTDot];
  (*dxdt)[kPsiW] = x[kPsiWDot];
  (*dxdt)[kYC] = x[kYCDot];
  (*dxdt)[kPhiC] = x[kPhiCDot];
  (*dxdt)[kYTDot] = yt_dd;
  (*dxdt)[kPsiTDot] = psit_dd;
  (*dxdt)[kPsiWDot] = psiw_dd;
  (*dxdt)[kYCDot] = yc_dd;
  (*dxdt)[kPhiCDot] = phic_dd;
  (*dxdt)[kBetaF] = x[kBetaFDot];
  // beta is the spin's departure from V / r0, which changes with the speed.
  (*dxdt)[kBetaFDot] =
      f.spin_moment_n_m / p.wheelset_spin_inertia_kg_m2 - motion.acceleration_m_per_s2 / r0_[0];
  (*dxdt)[kBetaR] = x[kBetaRDot];
  (*dxdt)[kBetaRDot] =
      r.spin_moment_n_m / p.wheelset_spin_inertia_kg_m2 - motion.acceleration_m_per_s2 / r0_[1];
  if (snapshot != nullptr) {
    snapshot->centreplate_moment_n_m = m_fc;
    snapshot->distance_m = s_t;
    snapshot->speed_m_per_s = v;
    snapshot->curvature_per_m = route_->CurvaturePerM(s_t);
    snapshot->cant_m = CantM(s_t);
  }
}

void HalfCarModel::CommitStep(const State& x, double t) {
  const HalfCarParameters& p = setup_.parameters;
  const double theta = x[kPsiT] + x[kPsiW] - BodyYawRad(route_->MotionAt(t).distance_m);
  const double play = p.centreplate_breakout_n_m / p.centreplate_stiffness_n_m_per_rad;
  slider_ = std::clamp(slider_, theta - play, theta + play);
}

}  // namespace wheelwear::vehicle
