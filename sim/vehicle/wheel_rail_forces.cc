#include "sim/vehicle/wheel_rail_forces.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace wheelwear::vehicle {
namespace {

double Side(const ContactPoint& c) { return c.left ? 1.0 : -1.0; }

double PlaneAngle(const ContactPoint& c, double roll_rad) {
  return c.contact_angle_rad + Side(c) * roll_rad;
}

}  // namespace

Eigen::Vector3d AxleDirection(double roll_rad, double yaw_rad) {
  return {-std::sin(yaw_rad) * std::cos(roll_rad), std::cos(yaw_rad) * std::cos(roll_rad),
          std::sin(roll_rad)};
}

ContactFrame MakeContactFrame(const ContactPoint& c, double roll_rad, double yaw_rad) {
  ContactFrame f;
  const double side = Side(c);
  f.plane_angle_rad = PlaneAngle(c, roll_rad);
  // The rail's normal, towards the track centre on the flange.
  f.normal = {0.0, -side * std::sin(f.plane_angle_rad), std::cos(f.plane_angle_rad)};
  // The wheel is a surface of revolution: it touches where its own normal is the rail's, on its
  // contact circle (arm a along the axle, radius r) at the radial direction that the normal
  // projects onto. So the normal force passes through the axle, and a yawed wheelset's contact
  // moves ahead of or behind the axle by about r psi tan(delta) (the contact point's lead).
  f.axle = AxleDirection(roll_rad, yaw_rad);
  const Eigen::Vector3d radial = (-f.normal + f.normal.dot(f.axle) * f.axle).normalized();
  f.position_m = side * c.arm_m * f.axle + c.rolling_radius_m * radial;
  f.rolling = f.axle.cross(f.normal).normalized();
  f.lateral = f.normal.cross(f.rolling);
  return f;
}

Creepages ExactCreepages(const ContactFrame& frame, const WheelsetMotion& m) {
  const double v = m.speed_m_per_s;
  const double omega = v / m.nominal_radius_m + m.spin_perturbation_rad_per_s;
  const Eigen::Vector3d w = omega * frame.axle + m.yaw_rate_rad_per_s * Eigen::Vector3d::UnitZ() +
                            m.roll_rate_rad_per_s * Eigen::Vector3d::UnitX();
  Eigen::Vector3d slip =
      Eigen::Vector3d(v, m.lateral_velocity_m_per_s, 0) + w.cross(frame.position_m);
  slip.z() -= slip.dot(frame.normal) / frame.normal.z();  // non-penetration fixes z'
  return {slip.dot(frame.rolling) / v, slip.dot(frame.lateral) / v, w.dot(frame.normal) / v};
}

Wrench ContactWrench(const ContactFrame& frame, const ContactForces& forces) {
  Wrench w;
  w.force_n =
      forces.normal_n * frame.normal + forces.fx_n * frame.rolling + forces.fy_n * frame.lateral;
  w.moment_n_m = frame.position_m.cross(w.force_n) + forces.mz_n_m * frame.normal;
  return w;
}

contact::HertzResult PatchHertz(double rolling_radius_m, double contact_angle_rad,
                                double wheel_transverse_radius_m, double rail_transverse_radius_m,
                                double normal_force_n, double youngs_modulus_pa,
                                double poisson_ratio, bool* conformal) {
  constexpr double kMaxConformity = 20.0;  // b/a
  contact::HertzResult h = contact::CalcWheelRailHertz(
      rolling_radius_m, contact_angle_rad, wheel_transverse_radius_m, rail_transverse_radius_m,
      normal_force_n, youngs_modulus_pa, poisson_ratio);
  *conformal = !h.ok() || h.patch.b_m > kMaxConformity * h.patch.a_m;
  if (!h.ok()) {
    const double e_star = youngs_modulus_pa / (2 * (1 - poisson_ratio * poisson_ratio));
    h = contact::CalcHertzFromCurvatures(0.5 * std::cos(contact_angle_rad) / rolling_radius_m, 0.05,
                                         normal_force_n, e_star);
  }
  return h;
}

namespace {

// The 2 x 2 equilibrium of two wheels whose unit loads put the wrenches `wl` and `wr` on the
// wheelset: N_l Fz_l + N_r Fz_r = W, N_l Mx_l + N_r Mx_r + M = 0.
std::array<double, 2> SolveWheelTotals(const Wrench& wl, const Wrench& wr, double vertical_load_n,
                                       double roll_moment_n_m) {
  const double a11 = wl.force_n.z(), a12 = wr.force_n.z();
  const double a21 = wl.moment_n_m.x(), a22 = wr.moment_n_m.x();
  const double det = a11 * a22 - a12 * a21;
  const double m = roll_moment_n_m;
  double nl = (vertical_load_n * a22 + a12 * m) / det;
  double nr = (-vertical_load_n * a21 - a11 * m) / det;
  if (!std::isfinite(nl) || !std::isfinite(nr)) {
    nl = 0.5 * vertical_load_n / a11;
    nr = 0.5 * vertical_load_n / a12;
  }
  // A wheel that would have to pull lifts; the other carries the load.
  if (nl < 0) return {0.0, std::max(0.0, vertical_load_n / a12)};
  if (nr < 0) return {std::max(0.0, vertical_load_n / a11), 0.0};
  return {nl, nr};
}

Wrench UnitWrench(const ContactFrame& frame, ContactForces per_newton) {
  per_newton.normal_n = 1.0;
  return ContactWrench(frame, per_newton);
}

// The wrench of a wheel whose patches, of unit wrenches `unit`, carry the shares `share` of its
// unit load.
Wrench SharedWrench(const Wrench* unit, int count, const double* share) {
  if (count == 1) return unit[0];
  Wrench w;
  for (int i = 0; i < count; ++i) {
    w.force_n += share[i] * unit[i].force_n;
    w.moment_n_m += share[i] * unit[i].moment_n_m;
  }
  return w;
}

}  // namespace

std::array<double, 2> EquilibriumNormalLoads(const ContactFrame& left, const ContactFrame& right,
                                             const ContactForces& left_per_newton,
                                             const ContactForces& right_per_newton,
                                             double vertical_load_n, double roll_moment_n_m) {
  return SolveWheelTotals(UnitWrench(left, left_per_newton), UnitWrench(right, right_per_newton),
                          vertical_load_n, roll_moment_n_m);
}

namespace {

// Each patch's k_i = (cos(gamma_i) / c_i)^(3/2), so that N_i(d) = k_i (d - g_i)+^(3/2): increasing
// and convex in the approach d. Computed once per set of patches (a pow and a cos each).
void PatchStiffness(const PatchLoad* patches, int count, double* k) {
  for (int i = 0; i < std::min(count, kMaxWheelPatches); ++i) {
    k[i] =
        std::pow(std::cos(patches[i].frame.plane_angle_rad) / patches[i].compliance_m_per_n23, 1.5);
  }
}

// SplitWheelLoad with the patches' stiffness k (PatchStiffness). `approach_m`, when given, starts
// Newton from the approach a last split found (EquilibriumPatchLoads' passes change the total
// little), and returns this split's.
void Split(const PatchLoad* patches, int count, const double* k, double total_n, double* loads_n,
           double* approach_m = nullptr) {
  if (count == 1 || !(total_n > 0)) {
    for (int i = 0; i < count; ++i) loads_n[i] = i == 0 ? std::max(0.0, total_n) : 0.0;
    return;
  }
  bool active[kMaxWheelPatches] = {};
  const int n = std::min(count, kMaxWheelPatches);
  int closest = 0;
  for (int i = 0; i < n; ++i) {
    active[i] = true;
    if (patches[i].gap_m < patches[closest].gap_m) closest = i;
  }
  for (int i = 0; i < count; ++i) loads_n[i] = i == closest ? total_n : 0.0;
  auto total = [&](double d, double* slope) {
    double sum = 0, ds = 0;
    for (int i = 0; i < n; ++i) {
      const double p = d - patches[i].gap_m;
      if (!active[i] || p <= 0) continue;
      const double r = std::sqrt(p);
      sum += k[i] * p * r;
      ds += 1.5 * k[i] * r;
    }
    *slope = ds;
    return sum;
  };
  // The approach lies between the closest patch's gap and the approach at which that patch alone
  // would carry the total: bracket, then Newton from above (it converges monotonically there on a
  // convex increasing function), bisecting when a step leaves the bracket.
  const double g0 = patches[closest].gap_m;
  const double d_alone = g0 + std::cbrt(total_n * total_n / (k[closest] * k[closest]));
  if (!(d_alone > g0) || !std::isfinite(d_alone)) return;
  // A start inside the bracket from a last split: Newton from below steps above the root and then
  // goes down monotonically, so any start converges; one close to the root saves most steps.
  const double last = approach_m != nullptr ? *approach_m : 0.0;
  for (int joined = 0; joined < n; ++joined) {
    double lo = g0, hi = d_alone, d = last > lo && last < hi ? last : hi;
    for (int it = 0; it < 100; ++it) {
      double slope = 0;
      const double f = total(d, &slope) - total_n;
      (f > 0 ? hi : lo) = d;
      if (std::abs(f) <= 1e-14 * total_n || hi - lo <= 1e-16) break;
      double next = slope > 0 ? d - f / slope : 0.5 * (lo + hi);
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      d = next;
    }
    // A patch whose ridge this approach closes is one region with a closer one: join the one with
    // the lowest ridge top to the closest and share again.
    int join = -1;
    for (int i = 0; i < n; ++i) {
      const double top = patches[i].gap_m + patches[i].ridge_m;
      if (active[i] && i != closest && d > top &&
          (join < 0 || top < patches[join].gap_m + patches[join].ridge_m)) {
        join = i;
      }
    }
    if (join >= 0) {
      active[join] = false;
      continue;
    }
    double sum = 0;
    for (int i = 0; i < count; ++i) {
      const double p = i < n && active[i] ? d - patches[i].gap_m : 0.0;
      loads_n[i] = p > 0 ? k[i] * p * std::sqrt(p) : 0.0;
      sum += loads_n[i];
    }
    // The total exactly, whatever the iteration left.
    for (int i = 0; i < count; ++i) loads_n[i] *= total_n / sum;
    if (approach_m != nullptr) *approach_m = d;
    return;
  }
}

}  // namespace

void SplitWheelLoad(const PatchLoad* patches, int count, double total_n, double* loads_n) {
  double k[kMaxWheelPatches] = {};
  PatchStiffness(patches, count, k);
  Split(patches, count, k, total_n, loads_n);
}

void EquilibriumPatchLoads(const PatchLoad* left, int left_count, const PatchLoad* right,
                           int right_count, double vertical_load_n, double roll_moment_n_m,
                           double* left_loads_n, double* right_loads_n) {
  // Start with the closest patches carrying all; each pass solves the wheels' totals with the
  // shares of the last, then shares each total by the common approach.
  double share_l[kMaxWheelPatches] = {1.0}, share_r[kMaxWheelPatches] = {1.0};
  // What does not change from pass to pass, once: each patch's stiffness and unit wrench.
  double k_l[kMaxWheelPatches] = {}, k_r[kMaxWheelPatches] = {};
  PatchStiffness(left, left_count, k_l);
  PatchStiffness(right, right_count, k_r);
  // (A wheel has at most kMaxWheelPatches patches.)
  const int nl = std::min(left_count, kMaxWheelPatches);
  const int nr = std::min(right_count, kMaxWheelPatches);
  Wrench unit_l[kMaxWheelPatches], unit_r[kMaxWheelPatches];
  for (int i = 0; i < nl; ++i) unit_l[i] = UnitWrench(left[i].frame, left[i].per_newton);
  for (int i = 0; i < nr; ++i) unit_r[i] = UnitWrench(right[i].frame, right[i].per_newton);
  double approach_l = 0, approach_r = 0;  // each wheel's last pass', to start the next from
  for (int pass = 0; pass < 50; ++pass) {
    const auto [tl, tr] =
        SolveWheelTotals(SharedWrench(unit_l, nl, share_l), SharedWrench(unit_r, nr, share_r),
                         vertical_load_n, roll_moment_n_m);
    Split(left, left_count, k_l, tl, left_loads_n, &approach_l);
    Split(right, right_count, k_r, tr, right_loads_n, &approach_r);
    double change = 0;
    auto update = [&change](const double* loads, int count, double t, double* share) {
      if (!(t > 0)) return;
      for (int i = 0; i < count; ++i) {
        change = std::max(change, std::abs(loads[i] / t - share[i]));
        share[i] = loads[i] / t;
      }
    };
    update(left_loads_n, left_count, tl, share_l);
    update(right_loads_n, right_count, tr, share_r);
    if (change < 1e-12) break;
  }
}

}  // namespace wheelwear::vehicle
