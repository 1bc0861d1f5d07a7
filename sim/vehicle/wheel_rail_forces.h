// A wheel's contact with its rail inside the wheelset, exact at any contact angle: the contact's
// frame, its creepages, the force and moment it puts on the wheelset, and the normal loads that
// hold the wheelset in vertical and roll equilibrium (docs/model.md, "Contact at any angle").
//
// Track axes: x forward, y to the left, z up, from the wheelset's centre. The wheelset rolls by
// phi about x (its left side up for phi > 0) and yaws by psi about z relative to the rails. A
// contact at contact angle delta (in the wheelset's frame, towards its flange) lies in a plane
// inclined by gamma = delta + phi on the left and delta - phi on the right; its normal is the
// rail's, fixed in the track (a rail is a cylinder along x).
#pragma once

#include <array>

#include <Eigen/Core>

#include "sim/contact/hertz.h"

namespace wheelwear::vehicle {

// Where a wheel touches, from the contact tables.
struct ContactPoint {
  bool left = true;
  double arm_m = 0;  // lateral distance from the wheelset's centre line, > 0
  double rolling_radius_m = 0;
  double contact_angle_rad = 0;  // delta, wheelset frame
};

// The contact's frame in track axes: the contact point from the wheelset's centre (where the
// wheel's normal is the rail's), the normal from the rail into the wheel, the rolling direction
// (the wheel's circumferential direction there, in the contact plane) and the lateral direction
// in the plane (normal x rolling), along which FASTSIM's fy acts.
struct ContactFrame {
  Eigen::Vector3d position_m, normal, rolling, lateral;
  Eigen::Vector3d axle;        // the wheelset's axle direction
  double plane_angle_rad = 0;  // gamma
};
ContactFrame MakeContactFrame(const ContactPoint& c, double roll_rad, double yaw_rad);

// The wheelset's axle direction in track axes.
Eigen::Vector3d AxleDirection(double roll_rad, double yaw_rad);

// The wheelset's motion relative to the rails, for its creepages.
struct WheelsetMotion {
  double speed_m_per_s = 0;             // V along the track
  double nominal_radius_m = 0;          // r0: Omega = V / r0 + beta' rolls free of creep
  double lateral_velocity_m_per_s = 0;  // relative to the rails
  double roll_rate_rad_per_s = 0;
  double yaw_rate_rad_per_s = 0;
  double spin_perturbation_rad_per_s = 0;  // beta' of (A.50)
};

struct Creepages {
  double longitudinal = 0, lateral = 0, spin_per_m = 0;
};

// The rigid slip of the wheel's material on the rail over V, in the contact's frame: the
// velocity (V, y', z') + w x p of the material at the contact point p, with w = Omega along the
// axle plus the yaw and roll rates, and z' whatever keeps the wheel on the rail (no slip along
// the normal, the thesis' (B.12)); the spin is w along the normal. At zero yaw and roll these are
// (B.17), (y' + r phi') / (V cos gamma) and (psi' cos gamma -/+ Omega sin delta) / V.
Creepages ExactCreepages(const ContactFrame& frame, const WheelsetMotion& m);

// What the rail exerts on the wheel, in the contact frame (FASTSIM's signs).
struct ContactForces {
  double normal_n = 0, fx_n = 0, fy_n = 0, mz_n_m = 0;
};

// Force and moment about the wheelset's centre, track axes.
struct Wrench {
  Eigen::Vector3d force_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment_n_m = Eigen::Vector3d::Zero();
};
Wrench ContactWrench(const ContactFrame& frame, const ContactForces& forces);

// The normal loads {left, right} under which the two contacts carry the wheelset's vertical load
// W and balance the roll moment `roll_moment_n_m` (about x) that the rest of the vehicle puts on
// the wheelset's centre (0 on tangent track; in a curve, the load transfer of the unbalanced
// lateral acceleration), given each contact's creep forces and spin moment per newton of its
// normal load. A negative load (the wheel would lift) is set to zero and the other carries W
// alone.
std::array<double, 2> EquilibriumNormalLoads(const ContactFrame& left, const ContactFrame& right,
                                             const ContactForces& left_per_newton,
                                             const ContactForces& right_per_newton,
                                             double vertical_load_n, double roll_moment_n_m = 0);

// Hertz for a patch (contact::CalcWheelRailHertz) where it can serve. `conformal` is set where it
// cannot: no solution (a non-positive relative curvature), or a patch more than 20 times wider
// than long, beyond which one constant curvature across it and Kalker's coefficients no longer
// describe it (the case that stopped the thesis' program). Without a solution the least curved
// convex patch (a relative transverse radius of 10 m) stands in, so that a run completes.
contact::HertzResult PatchHertz(double rolling_radius_m, double contact_angle_rad,
                                double wheel_transverse_radius_m, double rail_transverse_radius_m,
                                double normal_force_n, double youngs_modulus_pa,
                                double poisson_ratio, bool* conformal);

// One of a wheel's contact patches, for sharing its load (docs/model.md, "Several patches per
// wheel"). The wheel approaches its rail by one vertical elastic approach d; a patch at vertical
// gap g (undeformed, from the wheel's closest patch) and plane angle gamma is penetrated by
// (d - g) cos(gamma) along its normal, and Hertz's approach c N^(2/3) carries
// N = ((d - g)+ cos(gamma) / c)^(3/2).
struct PatchLoad {
  ContactFrame frame;
  ContactForces per_newton;  // creep forces and spin moment per newton of its normal load
  double gap_m = 0;
  double compliance_m_per_n23 = 0;  // c: Hertz's approach at 1 N
  // The gap's rise between this patch and a closer one (geometry::ContactPoint::ridge_m): where
  // the approach exceeds gap + ridge the two are one region, and this patch is joined to the
  // closest (it carries nothing of its own).
  double ridge_m = 1.0;
};

// The most patches a wheel may be given here.
constexpr int kMaxWheelPatches = 8;

// The loads of a wheel's `count` (at most kMaxWheelPatches) patches that add up to `total_n` at one
// common approach (Newton's method on d, safeguarded by bisection). One patch carries it all; a
// patch whose ridge the approach closes is joined to the closest one, lowest ridge first.
void SplitWheelLoad(const PatchLoad* patches, int count, double total_n, double* loads_n);

// The loads of every patch of the two wheels (EquilibriumNormalLoads with several patches per
// wheel): the wheelset's vertical and roll equilibrium fixes each wheel's total, the common
// approach shares it among the wheel's patches; iterated until the shares settle. With one patch
// per wheel it is EquilibriumNormalLoads, to the bit.
void EquilibriumPatchLoads(const PatchLoad* left, int left_count, const PatchLoad* right,
                           int right_count, double vertical_load_n, double roll_moment_n_m,
                           double* left_loads_n, double* right_loads_n);

}  // namespace wheelwear::vehicle
