// The 5-degree-of-freedom half-car model of an 80-ton open hopper car on random lateral track
// alignment (the DYNAMC role; thesis chapter 3 and Appendices A-C, read with docs/model.md). The
// equations are derived from the Lagrangian of Appendix C, not from its summaries; the derivation
// and the departures from (3.18)/(A.75) are in docs/model.md, "Vehicle dynamics".
//
// State (SI): truck lateral Y_T, truck yaw Psi_T, truck warp Psi_W, car body lateral Y_C and
// roll Phi_C, their rates, and the spin perturbation beta and its rate of the front and rear
// wheelsets (A.50). The centre-plate Coulomb slider (3.12)-(3.17) is a play operator on the
// centre-plate angle theta = Psi_T + Psi_W, applied at each stage from the step's start value
// and committed after each accepted step (HalfCarModel::CommitStep).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "sim/contact/fastsim.h"
#include "sim/contact/hertz.h"
#include "sim/core/constants.h"
#include "sim/core/units.h"
#include "sim/geometry/wheelset_geometry.h"
#include "sim/track/alignment.h"
#include "sim/track/route.h"

namespace wheelwear::vehicle {

struct HalfCarParameters {
  double wheelset_mass_kg;
  double sideframe_mass_kg;
  double bolster_mass_kg;
  double carbody_mass_kg;  // the whole car body; the half car carries half
  double wheelset_spin_inertia_kg_m2;
  double wheelset_yaw_inertia_kg_m2;
  double sideframe_yaw_inertia_kg_m2;
  double bolster_roll_inertia_kg_m2;
  double bolster_yaw_inertia_kg_m2;
  double carbody_roll_inertia_kg_m2;         // the whole car body
  double lateral_stiffness_n_per_m;          // K_BY, per side
  double vertical_stiffness_n_per_m;         // K_BZ, per side
  double warp_stiffness_n_m_per_rad;         // K_BPsi
  double centreplate_stiffness_n_m_per_rad;  // K_theta of the slider
  double centreplate_breakout_n_m;           // F_theta
  double lateral_damping_n_s_per_m;          // C_BY
  double vertical_damping_n_s_per_m;         // C_BZ
  double warp_damping_n_m_s_per_rad;         // C_BPsi
  double centreplate_damping_n_m_s_per_rad;  // C_CPsi
  double h1_m;                               // car body c.g. to wheelset centre line
  double h2_m;                               // car body c.g. to bolster c.g.
  double half_wheelbase_m;                   // L
  double half_sideframe_spacing_m;           // D
  // Half the distance between the car's truck centres: the car body, a chord between its two
  // trucks, turns relative to each truck in a curve. The thesis does not give it; 20 ft, as
  // 100-ton open hoppers of its time (about 40 ft between truck centres).
  double half_truck_centre_spacing_m;
};

// Fig. 20 of the thesis, converted to SI.
HalfCarParameters EmptyHopperCar();
// Empty plus 160,000 lb of lading in the car body (docs/model.md): its c.g. 4.32 ft above the empty
// body's, a block 10 ft wide and high for its roll inertia (docs/model.md states the numbers).
HalfCarParameters LoadedHopperCar();

// The load on the rails of one wheelset: half of the half car body plus the truck, N.
double WheelsetLoadN(const HalfCarParameters& p,
                     double gravity_m_per_s2 = units::kStandardGravity_m_per_s2);

struct ContactMaterial {
  double youngs_modulus_pa = constants::kSteelYoungsModulus_pa;
  double poisson_ratio = constants::kSteelPoissonRatio;
  double shear_modulus_pa() const { return youngs_modulus_pa / (2 * (1 + poisson_ratio)); }
};

enum Wheel { kLeftFront = 0, kRightFront = 1, kLeftRear = 2, kRightRear = 3 };
const char* WheelName(int wheel);  // "LF", "RF", "LR", "RR"

constexpr int kStateSize = 14;
using State = std::array<double, kStateSize>;
// Indices into State.
enum StateIndex : int {
  kYT = 0,
  kPsiT,
  kPsiW,
  kYC,
  kPhiC,
  kYTDot,
  kPsiTDot,
  kPsiWDot,
  kYCDot,
  kPhiCDot,
  kBetaF,
  kBetaFDot,
  kBetaR,
  kBetaRDot,
};

// What each wheel sees at one instant: where it touches, its creepages, its loads and forces.
struct WheelContact {
  double y_rel_m = 0;    // its wheelset's lateral displacement relative to the rails
  double wheel_y_m = 0;  // contact point on the wheel profile (own frame)
  double contact_angle_rad = 0;
  double rolling_radius_m = 0;
  double creep_x = 0, creep_y = 0, spin_per_m = 0;
  double normal_force_n = 0;
  double fx_n = 0, fy_n = 0, mz_n_m = 0;  // creep forces in the contact plane (Kalker's signs)
  double friction_coefficient = 0;        // the route's tread or flange friction there
  double a_m = 0, b_m = 0;  // Hertz semi-axes, or the non-Hertzian patch's equivalent ellipse's
  double gap_m = 0;         // vertical, undeformed, from the closest patch's
  bool flange_contact = false;
  // The patch model could not serve: Hertz on a conformal contact (regularised meanwhile), or
  // the non-Hertzian patch missing (Hertz meanwhile).
  bool conformal = false;
  // The non-Hertzian patch this one is blended from (geometry::PatchLookup), null with Hertz.
  const contact::KikPiotrowskiResult* kp_a = nullptr;
  const contact::KikPiotrowskiResult* kp_b = nullptr;
  double kp_t = 0;
};

struct Snapshot {
  // Each wheel's closest patch, and its further ones in the order of their gaps (docs/model.md,
  // "Several patches per wheel"): patch_count[w] - 1 of them, loaded or not (normal_force_n 0
  // where the wheel's elastic approach does not reach). dropped_patches: beyond the capacity.
  std::array<WheelContact, 4> wheels;
  std::array<std::array<WheelContact, geometry::kMaxPatches - 1>, 4> more_patches;
  std::array<int, 4> patch_count{1, 1, 1, 1};
  std::array<int, 4> dropped_patches{};
  // Wheel w's patch k (0: wheels[w]), k < patch_count[w].
  const WheelContact& patch(int w, int k) const {
    return k == 0 ? wheels[static_cast<size_t>(w)]
                  : more_patches[static_cast<size_t>(w)][static_cast<size_t>(k - 1)];
  }
  // A loaded patch of wheel w on its flange.
  bool flange_contact(int w) const {
    for (int k = 0; k < patch_count[static_cast<size_t>(w)]; ++k) {
      if (patch(w, k).flange_contact && patch(w, k).normal_force_n > 0) return true;
    }
    return false;
  }
  double alignment_front_m = 0, alignment_rear_m = 0;
  double roll_front_rad = 0, roll_rear_rad = 0;
  double centreplate_moment_n_m = 0;
  // Where the truck centre is on the route, and the track there.
  double distance_m = 0, speed_m_per_s = 0, curvature_per_m = 0, cant_m = 0;
  // Each wheelset's yaw relative to its rails (the local tangent and the alignment's slope).
  double angle_of_attack_front_rad = 0, angle_of_attack_rear_rad = 0;
};

struct HalfCarSetup {
  HalfCarParameters parameters;
  // The speed and friction of a case without a route (track::TangentRoute).
  double speed_m_per_s = 20.1168;  // 45 mph
  double friction_coefficient = 0.5;
  ContactMaterial material;
  int fastsim_nx = 10;  // the forces' grid at every stage
  int fastsim_ny = 10;
  // FASTSIM's totals corrected to Kalker's exact theory (sim/contact/exact_correction.h), or as
  // the thesis ran it (kNone, its presets).
  contact::FastsimCorrection fastsim_correction = contact::FastsimCorrection::kExact;
  double flange_contact_angle_rad = constants::kFlangeContactAngle_rad;
  // The patches each wheel carries (docs/model.md, "Several patches per wheel"), the closest
  // first; 1 is the thesis' one point per wheel, interpolated between the table's closest points
  // as the thesis' program did.
  int max_patches_per_wheel = geometry::kMaxPatches;
  // Kik and Piotrowski's non-Hertzian patches, which the contact tables must carry
  // (geometry::GeometryOptions::non_hertz_reference_load_n); false: Hertz's.
  bool non_hertz = false;
};

class HalfCarModel {
 public:
  // The contact tables of the front and rear wheelsets, the alignment and the route stay owned
  // by the caller and must outlive the model; a table can be swapped after a profile change.
  // The route gives the speed, the curvature, the cant and the friction along the track.
  HalfCarModel(const HalfCarSetup& setup, const geometry::ContactTable* front,
               const geometry::ContactTable* rear, const track::Alignment* alignment,
               const track::Route* route);
  // On tangent track at the setup's speed and friction (the thesis' runs).
  HalfCarModel(const HalfCarSetup& setup, const geometry::ContactTable* front,
               const geometry::ContactTable* rear, const track::Alignment* alignment);

  // Swap a wheelset's table (after a profile change); its nominal radius follows (from the
  // gauge tables when set).
  void SetTables(const geometry::ContactTable* front, const geometry::ContactTable* rear);
  // Where the gauge varies along the track (the route's widening, a measured gauge): each
  // wheelset's tables at several gauges, looked up at the gauge under it (GaugeM), in place of
  // SetTables' (which still give the nominal radii). Null: SetTables' only.
  void SetGaugeTables(const geometry::GaugeTables* front, const geometry::GaugeTables* rear,
                      double rail_gauge_m);
  // The rail gauge at s: the measured track's, else the case's widened by the route's.
  double GaugeM(double s_m) const;
  // The cant (the right rail's height over the left) and the track plane's roll at s: the
  // measured track's where it has them, else the route's.
  double CantM(double s_m) const;
  double CantRollRad(double s_m) const;
  // The creepages' R0 of each wheelset: its mean rolling radius in the centred position, where
  // rolling is free of creep (at rest on perfect track nothing moves).
  double nominal_radius_m(int wheelset) const { return r0_[wheelset]; }

  // How fast a wheelset's spin perturbation relaxes at speed v, 1/s: sum (r^2 f11) / (I v)
  // over its two centred contacts, f11 = G a b C11 their linear longitudinal creep coefficient
  // (Kalker). The mode is stiff at low speed: RK4 is stable only for steps below 2.785 / rate.
  double SpinRelaxationRatePerS(double speed_m_per_s) const {
    return spin_relaxation_m_per_s2_ / speed_m_per_s;
  }

  // dx/dt at time t; fills `snapshot` when given. Allocates nothing.
  void Derivative(const State& x, double t, State* dxdt, Snapshot* snapshot = nullptr) const;
  // After an accepted step to time t: commit the slider's position to the new centre-plate
  // angle.
  void CommitStep(const State& x, double t);
  double slider_angle_rad() const { return slider_; }
  void set_slider_angle_rad(double a) { slider_ = a; }

  const HalfCarSetup& setup() const { return setup_; }
  const geometry::ContactTable* table(int wheelset) const { return tables_[wheelset]; }
  // How far a wheelset's tables reach either way where the truck centre is at s_m: its table's
  // reach, or on a varying gauge the narrower of the two tables its gauge lies between.
  double TableReachM(int wheelset, double truck_s_m) const;
  const track::Route& route() const { return *route_; }
  double wheelset_load_n() const { return wheelset_load_n_; }

 private:
  struct Wheelset {
    double lateral_force_n, yaw_moment_n_m, spin_moment_n_m;
    double roll_rad, roll_rate_rad_per_s;  // from its contact table, for the car body's springs
  };
  // A wheelset's motion in the track-following frame of the truck centre (docs/model.md,
  // "Curves and routes").
  struct Kinematics {
    double s_m;  // its place on the route
    double speed_m_per_s;
    double lateral_m;  // from the track centre line at s_m (before the alignment)
    double lateral_rate_m_per_s;
    double yaw_rad;             // from the local tangent at s_m (before the alignment)
    double yaw_rate_rad_per_s;  // absolute: the track's turning included
    double beta_dot;
    double vertical_load_n;  // normal to the track plane
    double roll_moment_n_m;  // the load transfer the car body puts on it
  };
  Wheelset WheelsetForces(int index, const Kinematics& km, Snapshot* snapshot) const;
  // The nominal radii and the spin relaxation from the tables in use, the wheelsets centred.
  void Centre();
  // A wheelset's contact at a shift from its rails, at s_m on the route: from its gauge tables
  // at the gauge there when it has them, else from its table.
  geometry::GeometryLookup LookupAt(int wheelset, double y_rel_m, double s_m) const;
  // vehicle::PatchHertz for a patch of the tables, in this model's material.
  contact::HertzResult PatchHertz(const geometry::PatchLookup& p, double normal_force_n,
                                  bool* conformal) const;
  // A patch's Hertz at 1 N, from which its load's follows by N^(1/3) (a wheel with several).
  struct UnitPatch {
    contact::HertzResult hertz;
    bool conformal = false;
  };
  // A patch's Hertz semi-axes (scaled from `unit` when given) and FASTSIM forces at
  // `normal_force_n`, its creepages and friction set.
  void EvaluateWheel(const geometry::PatchLookup& p, double normal_force_n, const UnitPatch* unit,
                     WheelContact* c) const;
  // The car body's yaw relative to the track's tangent at the truck centre s_m: the body is the
  // chord to the other truck, 2 half_truck_centre_spacing_m behind. The centre plate turns by
  // Psi_T + Psi_W minus that.
  double BodyYawRad(double s_m) const;
  // The lateral acceleration in the track plane of a mass at rest in the track-following frame
  // (gravity in the cant, the curve's centripetal term), m/s^2, + left.
  double PlaneAcceleration(double s_m, double speed_m_per_s) const {
    return PlaneAcceleration(route_->CurvaturePerM(s_m), CantRollRad(s_m), speed_m_per_s);
  }
  static double PlaneAcceleration(double curvature_per_m, double roll_rad, double speed_m_per_s);

  HalfCarSetup setup_;
  const geometry::ContactTable* tables_[2];
  const geometry::GaugeTables* gauge_tables_[2] = {nullptr, nullptr};
  double rail_gauge_m_ = 0;
  const track::Alignment* alignment_;
  std::shared_ptr<const track::Route> own_route_;  // of the tangent-track constructor
  const track::Route* route_;
  contact::Fastsim fastsim_;
  mutable contact::StripPatch strips_;  // a non-Hertzian patch at its load, reused
  double wheelset_load_n_;
  // Derived inertias of (C.67)-(C.76).
  double m_t_, i_tt_, i_tw_, i_ww_, m_bc_, i_cc_, mbh2_;
  double slider_ = 0;  // alpha of (3.12)-(3.17)
  double r0_[2] = {0, 0};
  double spin_relaxation_m_per_s2_ = 0;  // the larger of the two wheelsets', times the speed
};

}  // namespace wheelwear::vehicle
