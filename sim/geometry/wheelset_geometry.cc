#include "sim/geometry/wheelset_geometry.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

namespace wheelwear::geometry {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double Lerp(double a, double b, double t) { return a + (b - a) * t; }

PatchLookup PatchOf(const ContactPoint& p) {
  return {p.gap_m,
          p.ridge_m,
          p.rolling_radius_m,
          p.contact_angle_rad,
          p.tape_line_distance_m,
          p.wheel_transverse_radius_m,
          p.rail_transverse_radius_m,
          p.lateral_arm_m,
          p.wheel_y_m,
          nullptr,
          nullptr,
          0.0};
}

SideLookup SideOf(const SideContact& s) {
  SideLookup l{};
  l.patches[0] = PatchOf(s.main);
  for (int k = 0; k < s.other_count; ++k) {
    l.patches[static_cast<size_t>(k + 1)] = PatchOf(s.others[static_cast<size_t>(k)]);
  }
  l.count = 1 + s.other_count;
  l.dropped = s.dropped;
  l.single = l.patches[0];
  return l;
}

GeometryLookup LookupOf(const GeometryRow& row) {
  GeometryLookup l{};
  l.roll_rad = row.roll_rad;
  l.delta_r_m = row.delta_r_m;
  l.left = SideOf(row.left);
  l.right = SideOf(row.right);
  return l;
}

// Sorts the few items at `v` by increasing key, stably (std::sort's bounds on a handful of items
// draw GCC 12's -Warray-bounds false positive).
template <typename T, typename Key>
void InsertionSort(T* v, size_t n, Key key) {
  for (size_t i = 1; i < n; ++i) {
    const T x = v[i];
    size_t j = i;
    for (; j > 0 && key(x) < key(v[j - 1]); --j) v[j] = v[j - 1];
    v[j] = x;
  }
}

// How far the gap rises between local minimum i and the nearest lower point on either side (the
// lower of the two rises; infinite towards a side with none): a minimum separated from a closer
// one by a ridge lower than the elastic approach is part of the same contact region.
double Prominence(const std::vector<double>& gaps, size_t i) {
  double rise = kInf;
  for (const int dir : {-1, 1}) {
    double top = gaps[i];
    for (size_t j = i; dir < 0 ? j > 0 : j + 1 < gaps.size();) {
      j = dir < 0 ? j - 1 : j + 1;
      if (gaps[j] < gaps[i]) {
        rise = std::min(rise, top - gaps[i]);
        break;
      }
      top = std::max(top, gaps[j]);
    }
  }
  return rise;
}

// Vertex of the parabola through (-1, a), (0, b), (1, c): offset in [-0.5, 0.5] and value.
void ParabolicMinimum(double a, double b, double c, double* offset, double* value) {
  const double denom = a - 2 * b + c;
  if (!(denom > 0) || !std::isfinite(a) || !std::isfinite(c)) {
    *offset = 0;
    *value = b;
    return;
  }
  *offset = std::clamp(0.5 * (a - c) / denom, -0.5, 0.5);
  *value = b - 0.25 * (a - c) * *offset;
}

// Two rows or lookups of one wheel blended (BlendLookups).
SideLookup InterpolateSide(const SideLookup& a, const SideLookup& b, double t, double fade_gap_m);

}  // namespace

TrackSetup EuropeanTrackSetup() {
  TrackSetup t;
  t.rail_gauge_m = 1.435;
  t.gauge_depth_m = 0.014;
  t.flange_back_distance_m = 1.360;
  t.left_nominal_radius_m = t.right_nominal_radius_m = 0.46;
  return t;
}

void WheelsetGeometry::PrepareWheel(Side* side, const profile::Profile& wheel,
                                    double nominal_radius) const {
  side->wheel = profile::SmoothedProfile(wheel, options_.smoothing);
  side->wheel_back_y =
      std::isnan(options_.flange_back_y_m) ? side->wheel.y_min() : options_.flange_back_y_m;
  side->wheel_z_taping = side->wheel.Z(0.0);
  side->taping_half_m = 0.5 * track_.flange_back_distance_m - side->wheel_back_y;
  side->nominal_radius = nominal_radius;
}

void WheelsetGeometry::PrepareRail(Side* side, const profile::Profile& rail) const {
  side->rail = profile::SmoothedProfile(rail, options_.smoothing);
  const double c = std::cos(track_.rail_cant_rad), s = std::sin(track_.rail_cant_rad);
  const auto& zr = side->rail.grid_z();
  std::vector<double> us(zr.size()), zs(zr.size());
  size_t top = 0;
  for (size_t i = 0; i < zr.size(); ++i) {
    const double y = side->rail.grid_y(i);
    // Inward cant: the head faces the track centre, so its field side (y > 0) rises.
    us[i] = y * c - zr[i] * s;
    zs[i] = zr[i] * c + y * s;
    if (zs[i] > zs[top]) top = i;
  }
  // The gauge point: from the top towards the gauge side, where the head is gauge_depth below
  // its top.
  const double z_gauge = zs[top] - track_.gauge_depth_m;
  double u_gauge = us.front();
  for (size_t i = top; i > 0; --i) {
    if (zs[i - 1] <= z_gauge) {
      u_gauge = Lerp(us[i], us[i - 1], (z_gauge - zs[i]) / (zs[i - 1] - zs[i]));
      break;
    }
  }
  side->rail_u_front = us.front();
  side->rail_u_gauge = u_gauge;
  PlaceRail(side);
  side->rail_offset_z = -zs[top];
  // The surface as a function of the outward lateral position in the track frame.
  const double h = options_.rail_grid_step_m;
  side->rail_inv_step = 1.0 / h;
  const size_t n = static_cast<size_t>((us.back() - us.front()) / h) + 1;
  side->rail_z.assign(n, 0.0);
  size_t k = 0;
  for (size_t i = 0; i < n; ++i) {
    const double u = us.front() + h * static_cast<double>(i);
    while (k + 2 < us.size() && us[k + 1] < u) ++k;
    const double t = std::clamp((u - us[k]) / (us[k + 1] - us[k]), 0.0, 1.0);
    side->rail_z[i] = Lerp(zs[k], zs[k + 1], t) + side->rail_offset_z;
  }
}

void WheelsetGeometry::PlaceRail(Side* side) const {
  side->rail_offset_y = 0.5 * track_.rail_gauge_m - side->rail_u_gauge;
  side->rail_y0 = side->rail_u_front + side->rail_offset_y;
}

WheelsetGeometry WheelsetGeometry::WithRailGauge(double gauge_m, double extra_shift_m) const {
  WheelsetGeometry g = *this;
  g.track_.rail_gauge_m = gauge_m;
  g.options_.max_shift_m += extra_shift_m;
  g.PlaceRail(&g.left_);
  g.PlaceRail(&g.right_);
  return g;
}

WheelsetGeometry::WheelsetGeometry(const profile::Profile& left_wheel,
                                   const profile::Profile& right_wheel,
                                   const profile::Profile& left_rail,
                                   const profile::Profile& right_rail, const TrackSetup& track,
                                   const GeometryOptions& options)
    : track_(track), options_(options) {
  PrepareWheel(&left_, left_wheel, track.left_nominal_radius_m);
  PrepareWheel(&right_, right_wheel, track.right_nominal_radius_m);
  PrepareRail(&left_, left_rail);
  PrepareRail(&right_, right_rail);
}

void WheelsetGeometry::SetWheel(bool left, const profile::Profile& wheel) {
  Side* side = left ? &left_ : &right_;
  const double datum = side->wheel_z_taping;
  const double back = side->wheel_back_y;
  PrepareWheel(side, wheel, left ? track_.left_nominal_radius_m : track_.right_nominal_radius_m);
  side->wheel_z_taping = datum;
  side->wheel_back_y = back;
  side->taping_half_m = 0.5 * track_.flange_back_distance_m - back;
}

// Each side is handled in its own outward coordinates u (field side positive): the right side's
// profiles are as given in their own frames, its shift and roll change sign.
WheelsetGeometry::SideMin WheelsetGeometry::Scan(const Side& side, double shift, double roll,
                                                 size_t lo, size_t hi,
                                                 std::vector<double>* gaps) const {
  const double c = std::cos(roll), s = std::sin(roll);
  const auto& wz = side.wheel.grid_z();
  const double z_offset = -side.nominal_radius - side.wheel_z_taping;
  const double rail_last = static_cast<double>(side.rail_z.size() - 1);
  SideMin best;
  best.gap = kInf;
  hi = std::min(hi, wz.size());
  for (size_t i = lo; i < hi; ++i) {
    const double uw = side.taping_half_m + side.wheel.grid_y(i);
    const double zw = wz[i] + z_offset;
    const double u = shift + uw * c - zw * s;
    const double q = (u - side.rail_y0) * side.rail_inv_step;
    double gap = kInf;
    if (q >= 0 && q < rail_last) {
      const size_t k = static_cast<size_t>(q);
      gap = uw * s + zw * c - Lerp(side.rail_z[k], side.rail_z[k + 1], q - static_cast<double>(k));
    }
    if (gaps != nullptr) (*gaps)[i] = gap;
    if (gap < best.gap) {
      best.gap = gap;
      best.index = i;
      best.u = u;
    }
  }
  if (std::isfinite(best.gap)) {
    // Height change of the point, u - shift, and the rail's slope times the point's lateral move
    // d u / d roll = -(height of the point above the axle).
    const double uw = side.taping_half_m + side.wheel.grid_y(best.index);
    const double zw = wz[best.index] + z_offset;
    const double q = std::clamp((best.u - side.rail_y0) * side.rail_inv_step, 0.0, rail_last - 1);
    const size_t k = static_cast<size_t>(q);
    const double rail_slope = (side.rail_z[k + 1] - side.rail_z[k]) * side.rail_inv_step;
    best.dgap_droll = (best.u - shift) + rail_slope * (uw * s + zw * c);
  }
  return best;
}

ContactPoint WheelsetGeometry::Point(const Side& side, double shift, double roll, double wheel_y,
                                     double gap) const {
  ContactPoint p;
  const double z = side.wheel.Z(wheel_y);
  const double slope = side.wheel.Slope(wheel_y);
  p.wheel_y_m = wheel_y;
  p.rolling_radius_m = side.nominal_radius - (z - side.wheel_z_taping);
  p.contact_angle_rad = std::atan(slope);
  // Curvatures below 1e-3 1/m (radii beyond 1 km) are a straight taper: flat, radius infinite.
  constexpr double kFlat = 1e-3;
  const double kw = side.wheel.Curvature(wheel_y);
  p.wheel_transverse_radius_m = std::abs(kw) > kFlat ? 1.0 / kw : kInf;  // material above
  p.tape_line_distance_m = -wheel_y;
  p.lateral_arm_m = side.taping_half_m + wheel_y;
  p.gap_m = gap;
  p.flange_contact = p.contact_angle_rad >= options_.flange_contact_angle_rad;
  // The touching point of the rail, back in the rail's own frame.
  const double c = std::cos(roll), s = std::sin(roll);
  const double uw = side.taping_half_m + wheel_y;
  const double zw = -side.nominal_radius + z - side.wheel_z_taping;
  const double u = shift + uw * c - zw * s - side.rail_offset_y;
  const double cc = std::cos(track_.rail_cant_rad), sc = std::sin(track_.rail_cant_rad);
  // Only the lateral coordinate is needed; the cant rotation is inverted at the rail's surface.
  double rail_y = u * cc;  // first guess, then Newton on y cos(beta) - z(y) sin(beta) = u
  for (int it = 0; it < 3; ++it) {
    const double zr = side.rail.Z(rail_y);
    const double f = rail_y * cc - zr * sc - u;
    rail_y -= f / (cc - side.rail.Slope(rail_y) * sc);
  }
  p.rail_y_m = rail_y;
  const double kr = side.rail.Curvature(rail_y);
  p.rail_transverse_radius_m = std::abs(kr) > kFlat ? -1.0 / kr : kInf;  // material below
  return p;
}

void WheelsetGeometry::OverRail(const Side& side, double shift, double roll, size_t* lo,
                                size_t* hi) const {
  // Roll moves a wheel point laterally by at most its height times the roll angle.
  const double kMargin = 1.2 * side.nominal_radius * std::abs(roll) + 1e-3;
  const double u_lo = side.rail_y0 - kMargin;
  const double u_hi =
      side.rail_y0 + static_cast<double>(side.rail_z.size()) / side.rail_inv_step + kMargin;
  const double y_lo = u_lo - shift - side.taping_half_m;
  const double y_hi = u_hi - shift - side.taping_half_m;
  const double n = static_cast<double>(side.wheel.grid_z().size());
  *lo = static_cast<size_t>(std::clamp((y_lo - side.wheel.y_min()) / side.wheel.step(), 0.0, n));
  *hi = static_cast<size_t>(
      std::clamp(std::ceil((y_hi - side.wheel.y_min()) / side.wheel.step()), 0.0, n));
}

SideContact WheelsetGeometry::Contact(const Side& side, double shift, double roll,
                                      const std::vector<double>& gaps, const SideMin& m) const {
  const size_t n = side.wheel.grid_z().size();
  SideContact out;
  double offset = 0, gap = m.gap;
  if (m.index > 0 && m.index + 1 < n) {
    ParabolicMinimum(gaps[m.index - 1], gaps[m.index], gaps[m.index + 1], &offset, &gap);
  }
  const double h = side.wheel.step();
  out.main = Point(side, shift, roll, side.wheel.grid_y(m.index) + offset * h, 0.0);
  // Further patches: the other local minima within the patch gap, closest first, each well apart
  // from those already taken.
  struct Candidate {
    double gap;
    size_t index;
    double ridge;
  };
  std::array<Candidate, 2 * kMaxPatches> found{};
  size_t n_found = 0;
  for (size_t i = 1; i + 1 < n; ++i) {
    if (!(gaps[i] <= gaps[i - 1] && gaps[i] < gaps[i + 1])) continue;
    const double g = gaps[i] - gap;
    if (!(g < options_.patch_gap_m)) continue;
    if (std::abs(side.wheel.grid_y(i) - out.main.wheel_y_m) < options_.two_point_min_separation_m) {
      continue;
    }
    const double ridge = Prominence(gaps, i);
    if (ridge < options_.patch_min_prominence_m) continue;
    if (n_found < found.size()) {
      found[n_found++] = {g, i, ridge};
    } else {
      ++out.dropped;  // beyond even the candidates' room: certainly beyond the patches'
    }
  }
  InsertionSort(found.data(), n_found, [](const Candidate& x) { return x.gap; });
  for (size_t k = 0; k < n_found; ++k) {
    const size_t i = found[k].index;
    double off = 0, g = gaps[i];
    ParabolicMinimum(gaps[i - 1], gaps[i], gaps[i + 1], &off, &g);
    const double y = side.wheel.grid_y(i) + off * h;
    bool apart = true;
    for (int j = 0; j < out.other_count; ++j) {
      apart = apart && std::abs(y - out.others[static_cast<size_t>(j)].wheel_y_m) >=
                           options_.two_point_min_separation_m;
    }
    if (!apart) continue;
    if (out.other_count == kMaxPatches - 1) {
      ++out.dropped;
      continue;
    }
    ContactPoint& o = out.others[static_cast<size_t>(out.other_count++)];
    o = Point(side, shift, roll, y, std::max(0.0, g - gap));
    o.ridge_m = std::min(found[k].ridge, kNoRidge);
  }
  out.two_point = out.other_count > 0 && out.others[0].gap_m < options_.two_point_gap_m;
  return out;
}

GeometryRow WheelsetGeometry::SolveRow(double y_w, double roll, size_t left_hint, size_t right_hint,
                                       std::vector<double>* gaps_left,
                                       std::vector<double>* gaps_right, size_t* left_index,
                                       size_t* right_index) const {
  // Both wheels touch: z_axle = -min gap on each side. Solve m_L(phi) = m_R(phi) by Newton with
  // the derivative of each side's gap at its contact point (SideMin::dgap_droll).
  // The iteration scans windows around the contact points; a full scan at the end confirms that
  // no other point comes closer, and gives the contact output.
  size_t fl_lo, fl_hi, fr_lo, fr_hi;
  // Rolls up to 1e-2 rad are covered by the margin of the first guess plus 2e-3 rad.
  OverRail(left_, y_w, std::abs(roll) + 2e-3, &fl_lo, &fl_hi);
  OverRail(right_, -y_w, std::abs(roll) + 2e-3, &fr_lo, &fr_hi);
  constexpr size_t kWindow = 40;  // grid points either side of the last contact
  auto window = [](size_t hint, size_t lo, size_t hi, size_t* wlo, size_t* whi) {
    if (hint == SIZE_MAX) {
      *wlo = lo;
      *whi = hi;
      return;
    }
    *wlo = std::max(lo, hint > kWindow ? hint - kWindow : 0);
    *whi = std::min(hi, hint + kWindow);
    if (*wlo >= *whi) {
      *wlo = lo;
      *whi = hi;
    }
  };
  size_t l_lo, l_hi, r_lo, r_hi;
  window(left_hint, fl_lo, fl_hi, &l_lo, &l_hi);
  window(right_hint, fr_lo, fr_hi, &r_lo, &r_hi);
  double phi = roll;
  SideMin l, r, full_l, full_r;
  // Points that cannot touch the rail are never scanned: mark them infinitely far.
  std::fill(gaps_left->begin(), gaps_left->begin() + static_cast<std::ptrdiff_t>(fl_lo), kInf);
  std::fill(gaps_left->begin() + static_cast<std::ptrdiff_t>(fl_hi), gaps_left->end(), kInf);
  std::fill(gaps_right->begin(), gaps_right->begin() + static_cast<std::ptrdiff_t>(fr_lo), kInf);
  std::fill(gaps_right->begin() + static_cast<std::ptrdiff_t>(fr_hi), gaps_right->end(), kInf);
  if (!options_.wheelset_roll) {
    // Held level: each wheel's closest point to its rail, no iteration.
    phi = 0;
    full_l = Scan(left_, y_w, phi, fl_lo, fl_hi, gaps_left);
    full_r = Scan(right_, -y_w, -phi, fr_lo, fr_hi, gaps_right);
  }
  for (int it = 0; it < 60 && options_.wheelset_roll; ++it) {
    l = Scan(left_, y_w, phi, l_lo, l_hi, nullptr);
    r = Scan(right_, -y_w, -phi, r_lo, r_hi, nullptr);
    // The right side's roll is -phi: its derivative changes sign. Steps are limited to 2 mrad
    // (roll angles are of that order), which keeps the iteration safe where the derivative nearly
    // vanishes (a wheel climbing its flange); a non-finite gap (no point of a wheel over its
    // rail) ends it with the last roll.
    const double residual = l.gap - r.gap;
    if (!std::isfinite(residual)) break;
    double step = residual / (l.dgap_droll + r.dgap_droll);
    if (!std::isfinite(step)) step = std::copysign(2e-3, residual);
    step = std::clamp(step, -2e-3, 2e-3);
    phi -= step;
    if (std::abs(residual) < 1e-11 || std::abs(step) < 1e-13 || it == 59) {
      full_l = Scan(left_, y_w, phi, fl_lo, fl_hi, gaps_left);
      full_r = Scan(right_, -y_w, -phi, fr_lo, fr_hi, gaps_right);
      const bool same = std::abs(full_l.gap - full_r.gap) < 1e-12;
      if (same || it == 59) break;
      // Another point came closer: iterate again around the new contact points.
      window(full_l.index, fl_lo, fl_hi, &l_lo, &l_hi);
      window(full_r.index, fr_lo, fr_hi, &r_lo, &r_hi);
      continue;
    }
    window(l.index, fl_lo, fl_hi, &l_lo, &l_hi);
    window(r.index, fr_lo, fr_hi, &r_lo, &r_hi);
  }
  GeometryRow row;
  row.y_w_m = y_w;
  row.roll_rad = phi;
  row.left = Contact(left_, y_w, phi, *gaps_left, full_l);
  row.right = Contact(right_, -y_w, -phi, *gaps_right, full_r);
  // Level, the wheels' gaps differ: the wheelset sits on the closer contact.
  row.vertical_m = options_.wheelset_roll ? -full_l.gap : -std::min(full_l.gap, full_r.gap);
  row.delta_r_m = row.left.main.rolling_radius_m - row.right.main.rolling_radius_m;
  *left_index = full_l.index;
  *right_index = full_r.index;
  return row;
}

GeometryRow WheelsetGeometry::CalcRow(double y_w, double roll_guess) const {
  std::vector<double> gl(left_.wheel.grid_z().size()), gr(right_.wheel.grid_z().size());
  size_t li, ri;
  return SolveRow(y_w, roll_guess, SIZE_MAX, SIZE_MAX, &gl, &gr, &li, &ri);
}

GeometryLookup WheelsetGeometry::LookupWithPatches(const GeometryRow& row,
                                                   const ContactTable& table) const {
  GeometryLookup l = LookupOf(row);
  if (!(options_.non_hertz_reference_load_n > 0)) return l;
  contact::KikPiotrowskiOptions kp;
  for (const bool left : {true, false}) {
    SideLookup& side = left ? l.left : l.right;
    for (int k = 0; k < side.count; ++k) {
      PatchLookup& p = side.patches[static_cast<size_t>(k)];  // the row's patch k (SideOf)
      const contact::Separation sep = CalcPatchSeparation(row, left, k);
      // A patch wider than its samples at the reference load (a second patch close to the first,
      // or a conformal tread) is made at a lower one, down to 1/1024 of it: the dynamics scale
      // every patch to its own load from its own reference.
      contact::KikPiotrowskiResult r;
      double load = options_.non_hertz_reference_load_n;
      for (int halving = 0; halving <= 10; ++halving, load *= 0.5) {
        r = contact::SolveKikPiotrowski(sep, load, options_.non_hertz_youngs_modulus_pa,
                                        options_.non_hertz_poisson_ratio, kp);
        if (r.condition != contact::NonHertzCondition::kBeyondData) break;
        // Straight to the first halving the samples can carry.
        while (halving < 10 && 0.5 * load > r.max_normal_force_n) {
          ++halving;
          load *= 0.5;
        }
      }
      if (!r.ok()) continue;  // Hertz's, flagged by its user
      // The contact frame's lateral axis is the track's y, the separation's s outwards.
      if (!left) contact::MirrorStripPatch(&r.patch);
      table.non_hertz_->push_back(std::move(r));
      p.kp_a = p.kp_b = &table.non_hertz_->back();
    }
    side.single = side.patches[0];
  }
  return l;
}

contact::Separation WheelsetGeometry::CalcPatchSeparation(const GeometryRow& row, bool left,
                                                          int patch) const {
  const SideContact& s = left ? row.left : row.right;
  auto point = [&s](int k) -> const ContactPoint& {
    return k == 0 ? s.main : s.others[static_cast<size_t>(k - 1)];
  };
  const double y = point(patch).wheel_y_m;
  double half_width = 0.02;
  for (int k = 0; k <= s.other_count; ++k) {
    if (k != patch) half_width = std::min(half_width, 0.5 * std::abs(point(k).wheel_y_m - y));
  }
  return CalcSeparation(row, left, y, half_width);
}

contact::Separation WheelsetGeometry::CalcSeparation(const GeometryRow& row, bool left,
                                                     double wheel_y_m, double half_width_m) const {
  const Side& side = left ? left_ : right_;
  // This side's outward shift and roll, as SolveRow scans it.
  const double shift = left ? row.y_w_m : -row.y_w_m;
  const double roll = left ? row.roll_rad : -row.roll_rad;
  const double c = std::cos(roll), sn = std::sin(roll);
  const double z_offset = -side.nominal_radius - side.wheel_z_taping;
  // A wheel point of the profile's own y in the track frame (outward u, z up).
  double lift = 0;  // the wheel lowered onto the rail at the point (heights are from the axle)
  auto wheel_at = [&](double y, double z) {
    const double uw = side.taping_half_m + y;
    const double zw = z + z_offset;
    return std::array<double, 2>{shift + uw * c - zw * sn, uw * sn + zw * c + lift};
  };
  const double rail_last = static_cast<double>(side.rail_z.size() - 1);
  auto rail_z = [&](double u) {
    const double q = std::clamp((u - side.rail_y0) * side.rail_inv_step, 0.0, rail_last - 1e-9);
    const auto k = static_cast<size_t>(q);
    return Lerp(side.rail_z[k], side.rail_z[k + 1], q - static_cast<double>(k));
  };
  // The contact plane: the wheel's tangent at the point, in the track frame.
  const std::array<double, 2> touch = wheel_at(wheel_y_m, side.wheel.Z(wheel_y_m));
  lift = rail_z(touch[0]) - touch[1];
  const std::array<double, 2> pc = wheel_at(wheel_y_m, side.wheel.Z(wheel_y_m));
  const double dy = 1e-5;
  const std::array<double, 2> pa = wheel_at(wheel_y_m - dy, side.wheel.Z(wheel_y_m - dy));
  const std::array<double, 2> pb = wheel_at(wheel_y_m + dy, side.wheel.Z(wheel_y_m + dy));
  const double theta = std::atan2(pb[1] - pa[1], pb[0] - pa[0]);
  const double ct = std::cos(theta), st = std::sin(theta);
  auto along = [&](double u, double z) { return (u - pc[0]) * ct + (z - pc[1]) * st; };
  auto normal = [&](double u, double z) { return -(u - pc[0]) * st + (z - pc[1]) * ct; };
  // The rail's surface in the contact frame, over the u the window can reach.
  std::vector<double> rail_s, rail_n;
  const double reach = 2.0 * half_width_m;
  // Only where the rail's surface is known: beyond its ends the separation is not sampled (a
  // patch that would reach there is beyond the model's data).
  const double u_first = std::max(pc[0] - reach, side.rail_y0);
  const double u_last = std::min(pc[0] + reach, side.rail_y0 + rail_last / side.rail_inv_step);
  for (double u = u_first; u <= u_last; u += options_.rail_grid_step_m) {
    const double z = rail_z(u);
    const double s = along(u, z);
    if (!rail_s.empty() && !(s > rail_s.back())) continue;  // keep s increasing
    rail_s.push_back(s);
    rail_n.push_back(normal(u, z));
  }
  contact::Separation out;
  const auto& wz = side.wheel.grid_z();
  // The wheel's grid points within the half width (a point's margin each side; the test below
  // decides), and the rail's sample after each, which moves on as s increases.
  const double first = (wheel_y_m - half_width_m - side.wheel.grid_y(0)) / side.wheel.step();
  const size_t i_lo = first > 1 ? static_cast<size_t>(first) - 1 : 0;
  const size_t i_hi =
      std::min(wz.size(), i_lo + static_cast<size_t>(2 * half_width_m / side.wheel.step() + 4));
  const size_t expected = i_hi - i_lo;
  for (auto* v :
       {&out.s_m, &out.separation_m, &out.rolling_curvature_per_m, &out.rolling_radius_m}) {
    v->reserve(expected);
  }
  size_t k = 0;
  for (size_t i = i_lo; i < i_hi; ++i) {
    const double y = side.wheel.grid_y(i);
    if (std::abs(y - wheel_y_m) > half_width_m) continue;
    const std::array<double, 2> p = wheel_at(y, wz[i]);
    const double s = along(p[0], p[1]);
    if (!out.s_m.empty() && !(s > out.s_m.back())) continue;
    // The first rail sample beyond s: on from the last one, or searched again where s went back
    // behind it (after a point beyond the rail's samples was passed over).
    if (k > 0 && !(rail_s[k - 1] <= s)) {
      k = static_cast<size_t>(std::upper_bound(rail_s.begin(), rail_s.end(), s) - rail_s.begin());
    }
    while (k < rail_s.size() && !(s < rail_s[k])) ++k;
    if (k == 0 || k >= rail_s.size()) continue;
    const double t = (s - rail_s[k - 1]) / (rail_s[k] - rail_s[k - 1]);
    const double radius = side.nominal_radius - (wz[i] - side.wheel_z_taping);
    const double slope = side.wheel.Slope(y);  // tan(delta)
    out.s_m.push_back(s);
    out.separation_m.push_back(normal(p[0], p[1]) - Lerp(rail_n[k - 1], rail_n[k], t));
    out.rolling_curvature_per_m.push_back(1.0 / (std::sqrt(1.0 + slope * slope) * 2.0 * radius));
    out.rolling_radius_m.push_back(radius);
  }
  return out;
}

int WheelsetGeometry::Shape(ContactTable* table) const {
  const double step = options_.shift_step_m;
  const int half = static_cast<int>(std::lround(options_.max_shift_m / step));
  table->y_min_ = -half * step;
  table->step_ = step;
  table->fade_gap_m_ = options_.patch_gap_m;
  return half;
}

ContactTable WheelsetGeometry::CalcTable() const {
  ContactTable table;
  const int half = Shape(&table);
  const double step = table.step_;
  table.rows_.resize(static_cast<size_t>(2 * half + 1));
  // From the centre outwards, each shift starting from its neighbour's roll and contacts.
  std::vector<double> gl(left_.wheel.grid_z().size()), gr(right_.wheel.grid_z().size());
  size_t centre_l, centre_r;
  const GeometryRow centre = SolveRow(0.0, 0.0, SIZE_MAX, SIZE_MAX, &gl, &gr, &centre_l, &centre_r);
  table.rows_[static_cast<size_t>(half)] = centre;
  for (int sign : {1, -1}) {
    double roll = centre.roll_rad;
    size_t li = centre_l, ri = centre_r;
    for (int k = 1; k <= half; ++k) {
      GeometryRow row = SolveRow(sign * k * step, roll, li, ri, &gl, &gr, &li, &ri);
      roll = row.roll_rad;
      table.rows_[static_cast<size_t>(half + sign * k)] = row;
    }
  }
  for (auto& row : table.rows_) row.vertical_m -= centre.vertical_m;
  table.lookup_.reserve(table.rows_.size());
  for (const auto& row : table.rows_) {
    table.lookup_.push_back(LookupWithPatches(row, table));
  }
  // Flange contact onsets, refined between the last row without and the first with it.
  auto onset = [&](int sign, bool left) -> std::optional<double> {
    for (int k = 0; k <= half; ++k) {
      const GeometryRow& row = table.rows_[static_cast<size_t>(half + sign * k)];
      if (!(left ? row.left : row.right).main.flange_contact) continue;
      if (k == 0) return 0.0;
      double lo = (k - 1) * step, hi = k * step;
      size_t li = SIZE_MAX, ri = SIZE_MAX;
      for (int it = 0; it < 14; ++it) {  // to step / 16384
        const double mid = 0.5 * (lo + hi);
        const GeometryRow m = SolveRow(sign * mid, row.roll_rad, li, ri, &gl, &gr, &li, &ri);
        ((left ? m.left : m.right).main.flange_contact ? hi : lo) = mid;
      }
      return hi;
    }
    return std::nullopt;
  };
  if (options_.flange_onsets) {
    table.onset_left_ = onset(1, true);
    table.onset_right_ = onset(-1, false);
  }
  return table;
}

ContactTable WheelsetGeometry::LazyTable() const {
  ContactTable table;
  const int half = Shape(&table);
  const size_t n = static_cast<size_t>(2 * half + 1);
  table.lookup_.resize(n);
  table.seeds_.resize(n);
  table.ready_.assign((n + ContactTable::kBlockRows - 1) / ContactTable::kBlockRows, false);
  table.source_ = std::make_shared<const WheelsetGeometry>(*this);
  table.MakeBlock((n / 2) / ContactTable::kBlockRows);  // the centre's, with the datum
  return table;
}

void WheelsetGeometry::FillBlock(const ContactTable& table, size_t block) const {
  const size_t n = table.lookup_.size();
  const size_t centre = n / 2;
  const size_t first = block * ContactTable::kBlockRows;
  const size_t end = std::min(first + ContactTable::kBlockRows, n);
  std::vector<double> gl(left_.wheel.grid_z().size()), gr(right_.wheel.grid_z().size());
  auto solve = [&](size_t k, const ContactTable::Seed& from) {
    // As CalcTable computes its shifts, to the bit.
    const double y = (static_cast<int>(k) - static_cast<int>(centre)) * table.step_;
    ContactTable::Seed& seed = table.seeds_[k];
    GeometryRow row = SolveRow(y, from.roll_rad, from.left_index, from.right_index, &gl, &gr,
                               &seed.left_index, &seed.right_index);
    seed.roll_rad = row.roll_rad;
    return row;
  };
  auto store = [&](size_t k, GeometryRow row) {
    row.vertical_m -= table.vertical_datum_m_;
    table.lookup_[k] = LookupWithPatches(row, table);
  };
  // The sweeps of CalcTable: the centre from roll 0 and full scans, each other row from its
  // inner neighbour's roll and contacts.
  if (first <= centre && centre < end) {
    const GeometryRow c = solve(centre, {0.0, SIZE_MAX, SIZE_MAX});
    table.vertical_datum_m_ = c.vertical_m;
    store(centre, c);
    for (size_t k = centre + 1; k < end; ++k) store(k, solve(k, table.seeds_[k - 1]));
    for (size_t k = centre; k-- > first;) store(k, solve(k, table.seeds_[k + 1]));
  } else if (first > centre) {
    for (size_t k = first; k < end; ++k) store(k, solve(k, table.seeds_[k - 1]));
  } else {
    for (size_t k = end; k-- > first;) store(k, solve(k, table.seeds_[k + 1]));
  }
}

void ContactTable::MakeBlock(size_t block) const {
  // The blocks between the centre's and this one first: each starts from its inner neighbour.
  const size_t centre_block = (lookup_.size() / 2) / kBlockRows;
  for (size_t b = centre_block;; b = b < block ? b + 1 : b - 1) {
    if (!ready_[b]) {
      source_->FillBlock(*this, b);
      ready_[b] = true;
    }
    if (b == block) break;
  }
}

GeometryLookup ContactTable::Lookup(double y_w) const {
  const double q = std::clamp((y_w - y_min_) / step_, 0.0, static_cast<double>(lookup_.size() - 1));
  size_t k = static_cast<size_t>(q);
  if (k + 1 >= lookup_.size()) k = lookup_.size() - 2;
  if (source_ != nullptr) {  // one test on a full table's path
    Ensure(k);
    Ensure(k + 1);
  }
  const double t = q - static_cast<double>(k);
  const GeometryLookup& a = lookup_[k];
  const GeometryLookup& b = lookup_[k + 1];
  GeometryLookup out;
  out.roll_rad = Lerp(a.roll_rad, b.roll_rad, t);
  // The interpolant's slope: the roll rate is (d phi/d y) y' (docs/model.md, "Vehicle
  // dynamics"; tested against non-penetration by wheel_rail_forces_test).
  out.roll_slope = (b.roll_rad - a.roll_rad) / step_;
  out.delta_r_m = Lerp(a.delta_r_m, b.delta_r_m, t);
  out.left = InterpolateSide(a.left, b.left, t, fade_gap_m_);
  out.right = InterpolateSide(a.right, b.right, t, fade_gap_m_);
  return out;
}

GeometryLookup BlendLookups(const GeometryLookup& a, const GeometryLookup& b, double t,
                            double fade_gap_m) {
  GeometryLookup out;
  out.roll_rad = Lerp(a.roll_rad, b.roll_rad, t);
  out.roll_slope = Lerp(a.roll_slope, b.roll_slope, t);
  out.delta_r_m = Lerp(a.delta_r_m, b.delta_r_m, t);
  out.left = InterpolateSide(a.left, b.left, t, fade_gap_m);
  out.right = InterpolateSide(a.right, b.right, t, fade_gap_m);
  return out;
}

size_t GaugeTables::Below(double gauge_m, size_t* own) const {
  const size_t n = gauges_m.size();
  if (n == 1 || gauge_m <= gauges_m.front()) {
    *own = 0;
    return SIZE_MAX;
  }
  if (gauge_m >= gauges_m.back()) {
    *own = n - 1;
    return SIZE_MAX;
  }
  const size_t k = static_cast<size_t>(std::upper_bound(gauges_m.begin(), gauges_m.end(), gauge_m) -
                                       gauges_m.begin() - 1);
  *own = k;
  return gauge_m == gauges_m[k] ? SIZE_MAX : k;
}

double GaugeTables::ReachM(double gauge_m) const {
  size_t own = 0;
  const size_t k = Below(gauge_m, &own);
  if (k == SIZE_MAX) return -tables[own].y_min_m();
  double reach = kInf;
  for (size_t i : {k, k + 1}) {  // each looked up with its wheels moved (Lookup)
    reach = std::min(reach, -tables[i].y_min_m() - 0.5 * std::abs(gauge_m - gauges_m[i]));
  }
  return reach;
}

GeometryLookup GaugeTables::Lookup(double y_w_m, double gauge_m) const {
  size_t own = 0;
  const size_t k = Below(gauge_m, &own);
  if (k == SIZE_MAX) return tables[own].Lookup(y_w_m);
  // A table at gauge g_k stands for gauge g with each rail moved out by (g - g_k) / 2: its left
  // wheel at the shift y - (g - g_k) / 2 and its right wheel at y + (g - g_k) / 2 (exact for a
  // wheelset held level; the roll's coupling of the two wheels is the error, 3 % of the move for
  // AAR wheels at the flange). Blending two such lookups then places the flange onsets right,
  // which blending the tables at one shift would not: there the closest patch jumps.
  auto moved = [&](size_t i) {
    const double d = 0.5 * (gauge_m - gauges_m[i]);
    const GeometryLookup l = tables[i].Lookup(y_w_m - d), r = tables[i].Lookup(y_w_m + d);
    GeometryLookup out;
    out.roll_rad = 0.5 * (l.roll_rad + r.roll_rad);
    out.roll_slope = 0.5 * (l.roll_slope + r.roll_slope);
    out.left = l.left;
    out.right = r.right;
    out.delta_r_m = l.left.single.rolling_radius_m - r.right.single.rolling_radius_m;
    return out;
  };
  const double t = (gauge_m - gauges_m[k]) / (gauges_m[k + 1] - gauges_m[k]);
  return BlendLookups(moved(k), moved(k + 1), t, tables[k].fade_gap_m());
}

namespace {

SideLookup InterpolateSide(const SideLookup& a, const SideLookup& b, double t, double fade_gap_m) {
  // Transverse radii are interpolated in curvature, which stays finite on straight tapers.
  auto lr = [t](double x, double y) {
    const double kx = 1.0 / x, ky = 1.0 / y;
    const double kk = kx + (ky - kx) * t;
    return kk != 0 ? 1.0 / kk : std::numeric_limits<double>::infinity();
  };
  auto mix = [&](const PatchLookup& x, const PatchLookup& y) {
    const contact::KikPiotrowskiResult* ka = x.kp_a != nullptr ? x.kp_a : y.kp_a;
    const contact::KikPiotrowskiResult* kb = y.kp_a != nullptr ? y.kp_a : x.kp_a;
    double kt = t;
    if (x.kp_a != x.kp_b || y.kp_a != y.kp_b) {  // lookups, not rows: the nearer one's pair
      const PatchLookup& near = t < 0.5 ? x : y;
      ka = near.kp_a;
      kb = near.kp_b;
      kt = near.kp_t;
    }
    return PatchLookup{Lerp(x.gap_m, y.gap_m, t),
                       Lerp(x.ridge_m, y.ridge_m, t),
                       Lerp(x.rolling_radius_m, y.rolling_radius_m, t),
                       Lerp(x.contact_angle_rad, y.contact_angle_rad, t),
                       Lerp(x.tape_line_distance_m, y.tape_line_distance_m, t),
                       lr(x.wheel_radius_m, y.wheel_radius_m),
                       lr(x.rail_radius_m, y.rail_radius_m),
                       Lerp(x.arm_m, y.arm_m, t),
                       Lerp(x.wheel_y_m, y.wheel_y_m, t),
                       ka,
                       kb,
                       kt};
  };
  // The patches of the two rows paired closest first by their places on the wheel: a patch that
  // moves fast along a conformal profile is still followed, and only what one row has more than
  // the other fades.
  std::array<PatchLookup, 2 * kMaxPatches> all;
  size_t n = 0;
  std::array<bool, kMaxPatches> a_used{}, b_used{};
  const size_t na = static_cast<size_t>(a.count), nb = static_cast<size_t>(b.count);
  for (size_t pairs = std::min(na, nb); pairs > 0; --pairs) {
    size_t bi = 0, bj = 0;
    double best = kInf;
    for (size_t i = 0; i < na; ++i) {
      for (size_t j = 0; j < nb; ++j) {
        const double d = std::abs(b.patches[j].wheel_y_m - a.patches[i].wheel_y_m);
        if (!a_used[i] && !b_used[j] && d < best) {
          best = d;
          bi = i;
          bj = j;
        }
      }
    }
    a_used[bi] = b_used[bj] = true;
    all[n++] = mix(a.patches[bi], b.patches[bj]);
  }
  for (size_t i = 0; i < na; ++i) {
    if (a_used[i]) continue;
    PatchLookup p = a.patches[i];  // vanishes before row b
    p.gap_m = Lerp(p.gap_m, std::max(fade_gap_m, p.gap_m), t);
    all[n++] = p;
  }
  for (size_t j = 0; j < static_cast<size_t>(b.count); ++j) {
    if (b_used[j]) continue;
    PatchLookup p = b.patches[j];  // appears after row a
    p.gap_m = Lerp(std::max(fade_gap_m, p.gap_m), p.gap_m, t);
    all[n++] = p;
  }
  SideLookup out{};
  out.single = mix(a.single, b.single);
  InsertionSort(all.data(), n, [](const PatchLookup& x) { return x.gap_m; });
  const double closest = all[0].gap_m;
  out.count = static_cast<int>(std::min<size_t>(n, kMaxPatches));
  out.dropped = std::max(a.dropped, b.dropped) + static_cast<int>(n) - out.count;
  for (size_t i = 0; i < static_cast<size_t>(out.count); ++i) {
    out.patches[i] = all[i];
    out.patches[i].gap_m -= closest;  // the closest touches
  }
  return out;
}

}  // namespace

std::vector<double> EquivalentConicity(const std::vector<double>& y, const std::vector<double>& dr,
                                       const std::vector<double>& amplitudes) {
  const size_t n = y.size();
  std::vector<double> out(amplitudes.size(), std::numeric_limits<double>::quiet_NaN());
  if (n < 3 || dr.size() != n) return out;
  const double h = y[1] - y[0];
  // The centre of the motion: the zero of Delta r (rising) nearest y = 0.
  double y0 = std::numeric_limits<double>::quiet_NaN();
  for (size_t i = 0; i + 1 < n; ++i) {
    if (dr[i] <= 0 && dr[i + 1] > 0) {
      const double z = y[i] - dr[i] * h / (dr[i + 1] - dr[i]);
      if (std::isnan(y0) || std::abs(z) < std::abs(y0)) y0 = z;
    }
  }
  if (std::isnan(y0)) return out;
  // V(y) = integral of Delta r from y0, piecewise quadratic (Delta r piecewise linear).
  std::vector<double> cum(n, 0.0);
  for (size_t i = 1; i < n; ++i) cum[i] = cum[i - 1] + 0.5 * h * (dr[i - 1] + dr[i]);
  auto raw_v = [&](double yy) {
    const double q = std::clamp((yy - y[0]) / h, 0.0, static_cast<double>(n - 1));
    size_t k = static_cast<size_t>(q);
    if (k + 1 >= n) k = n - 2;
    const double t = q - static_cast<double>(k);
    return cum[k] + h * (dr[k] * t + 0.5 * (dr[k + 1] - dr[k]) * t * t);
  };
  const double v0 = raw_v(y0);
  auto v = [&](double yy) { return raw_v(yy) - v0; };
  // The turning point on one side where V = E, walking out from y0 over the data's nodes; NaN
  // beyond the data.
  const size_t i0 =
      static_cast<size_t>(std::clamp((y0 - y[0]) / h, 0.0, static_cast<double>(n - 2)));
  auto turning = [&](double e, int dir) {
    double a = y0;
    size_t i = dir > 0 ? i0 + 1 : i0;
    while (true) {
      double b = y[i];
      if (v(b) >= e) {
        for (int it = 0; it < 60; ++it) {
          const double m = 0.5 * (a + b);
          (v(m) >= e ? b : a) = m;
        }
        return 0.5 * (a + b);
      }
      a = b;
      if (dir > 0 ? i + 1 >= n : i == 0) return std::numeric_limits<double>::quiet_NaN();
      i = dir > 0 ? i + 1 : i - 1;
    }
  };
  const double e_max = std::min(v(y.front()), v(y.back()));
  constexpr double kPi = std::numbers::pi;
  for (size_t j = 0; j < amplitudes.size(); ++j) {
    const double amp = amplitudes[j];
    double lo = 0, hi = e_max, y1 = 0, y2 = 0;
    if (!(e_max > 0)) continue;
    const double top_span = turning(e_max * (1 - 1e-12), 1) - turning(e_max * (1 - 1e-12), -1);
    if (!(top_span >= 2 * amp)) continue;  // the motion would leave the data
    for (int it = 0; it < 80; ++it) {
      const double e = 0.5 * (lo + hi);
      y1 = turning(e, -1);
      y2 = turning(e, 1);
      ((y2 - y1) < 2 * amp ? lo : hi) = e;
    }
    const double e = 0.5 * (lo + hi);
    y1 = turning(e, -1);
    y2 = turning(e, 1);
    // lambda = 2 integral dy / sqrt(2 (E - V)), with y = c - d cos(theta) to remove the turning
    // point singularities; equation y'' = -Delta r, so tan(gamma_e) = (2 pi / lambda)^2 / 2.
    const double c = 0.5 * (y1 + y2), d = 0.5 * (y2 - y1);
    constexpr int kNodes = 512;
    double integral = 0;
    for (int k = 0; k < kNodes; ++k) {
      const double th = (k + 0.5) * kPi / kNodes;
      const double yy = c - d * std::cos(th);
      const double gap = 2 * (e - v(yy));
      integral += d * std::sin(th) / std::sqrt(std::max(gap, 1e-300));
    }
    const double lambda = 2 * integral * kPi / kNodes;
    out[j] = 0.5 * std::pow(2 * kPi / lambda, 2);
  }
  return out;
}

std::vector<double> ConicityAmplitudes(double max_shift_m) {
  std::vector<double> a;
  for (int i = 0;; ++i) {
    const double x = 1e-3 + 5e-4 * i;
    if (x > max_shift_m - 1e-3 + 1e-12) break;
    a.push_back(x);
  }
  return a;
}

}  // namespace wheelwear::geometry
