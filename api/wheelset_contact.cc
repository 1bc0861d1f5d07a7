#include "api/wheelset_contact.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "api/jobspec.h"
#include "sim/contact/fastsim.h"
#include "sim/contact/kik_piotrowski.h"
#include "sim/core/constants.h"
#include "sim/core/field_error.h"
#include "sim/core/kept.h"
#include "sim/core/units.h"
#include "sim/geometry/wheelset_geometry.h"
#include "sim/vehicle/wheel_rail_forces.h"

namespace wheelwear::api {
namespace {

namespace v1 = wheelwear::v1;
using geometry::kMaxPatches;

constexpr int kGrid = 20;  // FASTSIM cells per strip and strips, as `wheelwear contact`
constexpr double kFlangeBackReach_m = 0.010;  // how far the flange back may lie beyond the profile

// One wheel's patches and their evaluation.
struct Wheel {
  bool left = true;
  int n = 0;
  std::array<geometry::ContactPoint, kMaxPatches> point;
  std::array<vehicle::PatchLoad, kMaxPatches> load;
  std::array<vehicle::Creepages, kMaxPatches> creep;
  std::array<double, kMaxPatches> normal_n{};
  std::array<contact::HertzResult, kMaxPatches> hertz;
  std::array<bool, kMaxPatches> conformal{};
  std::array<contact::FastsimTotals, kMaxPatches> totals;
  // The non-Hertzian model: each patch's separation, and its patch where the model holds.
  bool non_hertz = false;
  std::array<contact::Separation, kMaxPatches> separation;
  std::array<contact::KikPiotrowskiResult, kMaxPatches> kp;
  std::array<double, kMaxPatches> slip_fraction{};
  double vertical_n = 0, lateral_n = 0, approach_m = 0;
};

struct Material {
  double youngs_pa = 0, poisson = 0, shear_pa = 0, mu = 0;
  double rolling_rate_per_m = 0;  // Omega / V, for the non-Hertzian strips' own creepages
  contact::FastsimCorrection correction = contact::FastsimCorrection::kExact;
};

// FASTSIM's input but the patch: load, friction, creepages and material.
contact::FastsimInput Rolling(const Material& m, const vehicle::Creepages& creep, double load_n) {
  contact::FastsimInput in;
  in.normal_force_n = load_n;
  in.friction_coefficient = m.mu;
  in.creep_x = creep.longitudinal;
  in.creep_y = creep.lateral;
  in.spin_per_m = creep.spin_per_m;
  in.shear_modulus_pa = m.shear_pa;
  in.poisson_ratio = m.poisson;
  in.correction = m.correction;
  return in;
}

// The non-Hertzian patch at its load; false where the model does not hold (the patch reaches
// beyond its separation's samples).
// `approach_guess_m`: where the search for the approach starts (0: the method's own guess).
bool SolveNonHertz(const Material& m, size_t i, double approach_guess_m, Wheel* w) {
  contact::KikPiotrowskiOptions options;
  options.strips = kGrid;
  options.approach_guess_m = approach_guess_m;
  w->kp[i] = contact::SolveKikPiotrowski(w->separation[i], w->normal_n[i], m.youngs_pa, m.poisson,
                                         options);
  if (!w->kp[i].ok()) return false;
  // The contact frame's lateral axis is the track's y on both wheels, the separation's s
  // outwards: on the right wheel the strips are mirrored.
  if (!w->left) contact::MirrorStripPatch(&w->kp[i].patch);
  return true;
}

// FASTSIM on patch i as solved (the non-Hertzian patch where it holds, else Hertz's): its totals
// alone, or with `field` its local outputs too (the same totals to the bit).
contact::FastsimTotals Creep(const Material& m, const contact::Fastsim& fastsim, size_t i,
                             const Wheel& w, contact::FastsimField* field) {
  auto run = [&](const auto& input) {
    if (field == nullptr) return fastsim.CalcTotals(input);
    fastsim.CalcField(input, field);
    return field->totals;
  };
  contact::FastsimInput in = Rolling(m, w.creep[i], w.normal_n[i]);
  if (w.kp[i].ok()) {
    contact::StripPatchInput on = contact::OnPatch(in, w.kp[i].patch);
    on.rolling_rate_per_m = m.rolling_rate_per_m;
    return run(on);
  }
  in.a_m = w.hertz[i].patch.a_m;
  in.b_m = w.hertz[i].patch.b_m;
  return run(in);
}

// The patches at their loads: Hertz or the non-Hertzian patch, FASTSIM's totals, and the wheel's
// vertical and lateral (track y) force.
void Evaluate(const Material& m, const contact::Fastsim& fastsim, Wheel* w) {
  w->vertical_n = w->lateral_n = 0;
  for (int k = 0; k < w->n; ++k) {
    const auto i = static_cast<size_t>(k);
    w->totals[i] = {};
    // Press solves each patch at one load after another: its non-Hertzian patch's search starts
    // from the last solution's approach, scaled to the new load as Hertz's (N^(2/3)).
    const contact::KikPiotrowskiResult& last = w->kp[i];
    const double guess =
        last.ok() && last.normal_force_n > 0 && w->normal_n[i] > 0
            ? last.approach_m * std::cbrt(std::pow(w->normal_n[i] / last.normal_force_n, 2))
            : 0.0;
    w->kp[i].condition = contact::NonHertzCondition::kInvalidInput;
    if (!(w->normal_n[i] > 0)) continue;
    const geometry::ContactPoint& p = w->point[i];
    w->hertz[i] = vehicle::PatchHertz(p.rolling_radius_m, p.contact_angle_rad,
                                      p.wheel_transverse_radius_m, p.rail_transverse_radius_m,
                                      w->normal_n[i], m.youngs_pa, m.poisson, &w->conformal[i]);
    const bool non_hertz = w->non_hertz && SolveNonHertz(m, i, guess, w);
    // Beyond the non-Hertzian model's reach (or with Hertz chosen): Hertz, flagged where either
    // does not hold.
    if (w->non_hertz) w->conformal[i] = !non_hertz;
    const contact::FastsimTotals& t = w->totals[i] = Creep(m, fastsim, i, *w, nullptr);
    const vehicle::Wrench f =
        vehicle::ContactWrench(w->load[i].frame, {w->normal_n[i], t.fx_n, t.fy_n, t.mz_n_m});
    w->vertical_n += f.force_n.z();
    w->lateral_n += f.force_n.y();
  }
}

// Presses the wheel onto its rail until its vertical force is `load_n`: the patches share
// each trial total by their common approach (vehicle::SplitWheelLoad). The vertical force is
// nearly proportional to the total (the creep forces' share of it changes little with the
// load): the first step scales the total by the load over the force found, the next ones are
// secant steps (5-9 evaluations of every patch became 3-4). FASTSIM's totals serve the pressing;
// its local outputs (the slip area) are made once, at the load found.
std::optional<std::string> Press(const Material& m, double load_n, contact::FastsimField* field,
                                 Wheel* w) {
  const contact::Fastsim fastsim(kGrid, kGrid);
  double total = load_n / std::max(0.1, w->load[0].frame.normal.z());
  double last_total = 0, last_vertical = 0;
  for (int it = 0; it < 60; ++it) {
    vehicle::SplitWheelLoad(w->load.data(), w->n, total, w->normal_n.data());
    Evaluate(m, fastsim, w);
    // The patches share the load by their own stiffness: a non-Hertzian patch's approach at its
    // load over the load^(2/3) of Hertz's law, for the next split.
    for (int k = 0; k < w->n; ++k) {
      const auto i = static_cast<size_t>(k);
      if (w->kp[i].ok()) {
        w->load[i].compliance_m_per_n23 =
            w->kp[i].approach_m / std::cbrt(w->normal_n[i] * w->normal_n[i]);
      }
    }
    if (!(w->vertical_n > 0)) {
      return std::string(w->left ? "left" : "right") +
             " wheel: its creep forces lift it off its rail at this position (flange climb): no "
             "normal load carries vertical_load_n";
    }
    if (std::abs(w->vertical_n - load_n) <= 1e-12 * load_n) break;
    double next = total * load_n / w->vertical_n;
    if (it > 0 && w->vertical_n != last_vertical) {
      const double secant =
          total - (w->vertical_n - load_n) * (total - last_total) / (w->vertical_n - last_vertical);
      if (secant > 0.5 * next && secant < 2 * next) next = secant;
    }
    last_total = total;
    last_vertical = w->vertical_n;
    total = next;
  }
  for (int k = 0; k < w->n; ++k) {
    const auto i = static_cast<size_t>(k);
    w->slip_fraction[i] = 0;
    if (w->normal_n[i] > 0) {
      Creep(m, fastsim, i, *w, field);
      w->slip_fraction[i] = field->slip_area_fraction;
    }
  }
  // The approach from the closest loaded patch's own approach along its normal.
  for (int k = 0; k < w->n; ++k) {
    const auto i = static_cast<size_t>(k);
    if (!(w->normal_n[i] > 0)) continue;
    const double approach = w->kp[i].ok() ? w->kp[i].approach_m : w->hertz[i].patch.approach_m;
    w->approach_m = w->load[i].gap_m + approach / std::cos(w->load[i].frame.plane_angle_rad);
    break;
  }
  return std::nullopt;
}

void Output(const Wheel& w, double shift_m, v1::WheelsetContactWheel* out) {
  out->set_vertical_force_n(w.vertical_n);
  out->set_lateral_force_n(w.lateral_n);
  out->set_approach_m(w.approach_m);
  for (int k = 0; k < w.n; ++k) {
    const auto i = static_cast<size_t>(k);
    if (!(w.normal_n[i] > 0)) continue;
    const geometry::ContactPoint& p = w.point[i];
    v1::WheelsetContactPatch* q = out->add_patches();
    q->set_track_lateral_m(shift_m + w.load[i].frame.position_m.y());
    q->set_rail_lateral_m(p.rail_y_m);
    q->set_wheel_lateral_m(p.wheel_y_m);
    q->set_contact_angle_rad(p.contact_angle_rad);
    q->set_normal_force_n(w.normal_n[i]);
    q->mutable_creepage()->set_longitudinal(w.creep[i].longitudinal);
    q->mutable_creepage()->set_lateral(w.creep[i].lateral);
    q->mutable_creepage()->set_spin_per_m(w.creep[i].spin_per_m);
    q->set_fx_n(w.totals[i].fx_n);
    q->set_fy_n(w.totals[i].fy_n);
    q->set_mz_n_m(w.totals[i].mz_n_m);
    q->set_slip_area_fraction(w.slip_fraction[i]);
    if (w.kp[i].ok()) {
      const contact::KikPiotrowskiResult& kp = w.kp[i];
      q->set_a_m(kp.patch.equivalent_a_m);
      q->set_b_m(kp.patch.equivalent_b_m);
      q->set_area_m2(kp.area_m2);
      q->set_max_pressure_pa(kp.max_pressure_pa);
      q->set_model("KIK_PIOTROWSKI");
    } else {
      const contact::HertzPatch& h = w.hertz[i].patch;
      q->set_a_m(h.a_m);
      q->set_b_m(h.b_m);
      q->set_area_m2(units::kPi * h.a_m * h.b_m);
      q->set_max_pressure_pa(h.p0_pa);
      q->set_model("HERTZ");
    }
    if (w.conformal[i]) q->add_flags("beyond_validity");
  }
}

std::optional<std::string> Check(bool ok, const char* field, const char* reason, double value) {
  if (ok) return std::nullopt;
  return FieldError(field, reason, value);
}

// The wheelset's geometry and its centre row: the last two this thread made from the same
// profiles (their points), track and options, else made. A sweep over the positions of one
// wheelset, the service's common use, prepares its profiles and solves its centre row once.
struct PreparedGeometry {
  std::shared_ptr<const geometry::WheelsetGeometry> geometry;
  geometry::GeometryRow centre;
};

PreparedGeometry Prepare(const std::array<profile::Profile, 4>& p,
                         const geometry::TrackSetup& track,
                         const geometry::GeometryOptions& options) {
  // Options beyond these are EvaluateWheelsetContact's own, the same for every request.
  const std::array<double, 9> scalars = {track.rail_cant_rad,
                                         track.rail_gauge_m,
                                         track.gauge_depth_m,
                                         track.flange_back_distance_m,
                                         track.left_nominal_radius_m,
                                         track.right_nominal_radius_m,
                                         options.smoothing.cutoff_wavelength_m,
                                         options.smoothing.grid_step_m,
                                         options.flange_back_y_m};
  struct Made {
    std::array<profile::Profile, 4> profiles;
    std::array<double, 9> scalars;
    PreparedGeometry prepared;
  };
  auto same = [&](const Made& m) {
    for (size_t i = 0; i < scalars.size(); ++i) {
      // A NaN (no flange back given) matches a NaN.
      const double a = m.scalars[i], b = scalars[i];
      if (!(a == b || (std::isnan(a) && std::isnan(b)))) return false;
    }
    // Bit for bit (memcmp, several times faster than comparing doubles one by one): a point that
    // differs only as -0 from 0 makes the geometry again, which is merely slower.
    auto same_bits = [](const std::vector<double>& a, const std::vector<double>& b) {
      return a.size() == b.size() &&
             (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
    };
    for (size_t i = 0; i < p.size(); ++i) {
      if (!same_bits(m.profiles[i].y_m, p[i].y_m) || !same_bits(m.profiles[i].z_m, p[i].z_m)) {
        return false;
      }
    }
    return true;
  };
  return KeptPerThread<Made, 2>(same,
                                [&] {
                                  auto g = std::make_shared<const geometry::WheelsetGeometry>(
                                      p[0], p[1], p[2], p[3], track, options);
                                  const geometry::GeometryRow centre = g->CalcRow(0.0);
                                  return Made{p, scalars, {std::move(g), centre}};
                                })
      .prepared;
}

// Validates and evaluates; empty on success, else "field: reason (got value)".
std::optional<std::string> Evaluate(const v1::EvaluateWheelsetContactRequest& r,
                                    const ProfileLookup& lookup,
                                    v1::EvaluateWheelsetContactResponse* response) {
  geometry::TrackSetup track;
  if (auto e = ToTrackSetup(r.track(), "track", &track)) return e;
  Material m{.youngs_pa = 0,  // from G and nu, below: one steel for both bodies
             .poisson = r.has_poisson_ratio() ? r.poisson_ratio() : constants::kSteelPoissonRatio,
             .shear_pa =
                 r.has_shear_modulus_pa() ? r.shear_modulus_pa() : constants::kSteelShearModulus_pa,
             .mu = r.has_friction_coefficient() ? r.friction_coefficient() : 0.5};
  for (auto e : {
           Check(std::abs(r.shift_m()) <= 0.05, "shift_m", "must be within +/-0.05 m", r.shift_m()),
           Check(std::abs(r.yaw_rad()) <= 0.1, "yaw_rad", "must be within +/-0.1 rad", r.yaw_rad()),
           Check(r.vertical_load_n() > 0 && r.vertical_load_n() <= 1e7, "vertical_load_n",
                 "must be in (0, 1e7] N", r.vertical_load_n()),
           // The creepages are slip over speed: below 1 cm/s they are not rolling contact's.
           Check(r.speed_m_per_s() >= 0.01 && r.speed_m_per_s() <= 100, "speed_m_per_s",
                 "must be in [0.01, 100] m/s", r.speed_m_per_s()),
           Check(!r.has_pitch_rate_rad_per_s() ||
                     (r.pitch_rate_rad_per_s() > 0 && r.pitch_rate_rad_per_s() < 1e4),
                 "pitch_rate_rad_per_s", "must be positive (rolling forward), below 1e4 rad/s",
                 r.pitch_rate_rad_per_s()),
           Check(m.mu >= 0 && m.mu <= 2, "friction_coefficient", "must be in [0, 2]", m.mu),
           Check(m.shear_pa > 1e9 && m.shear_pa < 1e12, "shear_modulus_pa",
                 "must be in (1e9, 1e12) Pa", m.shear_pa),
           Check(m.poisson >= 0 && m.poisson < 0.5, "poisson_ratio", "must be in [0, 0.5)",
                 m.poisson),
           Check(v1::ContactModel_IsValid(r.contact_model()), "contact_model",
                 "must be a ContactModel: UNSPECIFIED, HERTZ or KIK_PIOTROWSKI", r.contact_model()),
       }) {
    if (e) return e;
  }
  if (auto e = ToFastsimCorrection(r.creep_force_model(), "creep_force_model", &m.correction)) {
    return e;
  }
  std::array<profile::Profile, 4> p;
  if (auto e = ResolveWheelsetProfiles(r.left_wheel(), r.right_wheel(), r.left_rail(),
                                       r.right_rail(), lookup, &p)) {
    return e;
  }
  geometry::GeometryOptions options;
  options.flange_onsets = false;
  if (r.has_profile_smoothing_m()) {
    const double l = r.profile_smoothing_m();
    if (!(l >= 0 && l <= 0.05)) {
      return FieldError("profile_smoothing_m", "must be in [0, 0.05] m", l);
    }
    options.smoothing.cutoff_wavelength_m = l;
  }
  if (r.has_flange_back_y_m()) {
    // The plane may lie a little beyond the innermost measured point (the Manchester
    // benchmark's flange back at -70 mm on an S1002 measured from -69.61 mm): it only places the
    // profile, half the back-to-back distance from the track's centre.
    for (size_t i = 0; i < 2; ++i) {
      const double y = r.flange_back_y_m();
      const double from = p[i].y_m.front() - kFlangeBackReach_m, to = p[i].y_m.back();
      if (!(y >= from && y < to)) {
        return FieldError("flange_back_y_m",
                          std::string("must lie on the ") + (i == 0 ? "left" : "right") +
                              " wheel's profile or at most 10 mm inside its innermost point, in [" +
                              std::to_string(from) + ", " + std::to_string(to) + ") m",
                          y);
      }
    }
    options.flange_back_y_m = r.flange_back_y_m();
  }
  const PreparedGeometry prepared = Prepare(p, track, options);
  const geometry::WheelsetGeometry& g = *prepared.geometry;
  const geometry::GeometryRow row = g.CalcRow(r.shift_m());
  const geometry::GeometryRow& centre = prepared.centre;

  const double v = r.speed_m_per_s();
  const double r0 = track.left_nominal_radius_m;
  const double omega = r.has_pitch_rate_rad_per_s() ? r.pitch_rate_rad_per_s() : v / r0;
  vehicle::WheelsetMotion motion;
  motion.speed_m_per_s = v;
  motion.nominal_radius_m = v / omega;  // Omega = V / r0 + beta', beta' = 0
  m.rolling_rate_per_m = omega / v;
  contact::FastsimField field(kGrid, kGrid);  // scratch for every evaluation of the request
  m.youngs_pa = 2 * m.shear_pa * (1 + m.poisson);
  std::array<Wheel, 2> wheels;
  for (int side = 0; side < 2; ++side) {
    Wheel& w = wheels[static_cast<size_t>(side)];
    const geometry::SideContact& s = side == 0 ? row.left : row.right;
    w.left = side == 0;
    w.n = 1 + s.other_count;
    w.non_hertz = r.contact_model() == v1::CONTACT_MODEL_KIK_PIOTROWSKI;
    for (int k = 0; k < w.n; ++k) {
      const auto i = static_cast<size_t>(k);
      w.point[i] = k == 0 ? s.main : s.others[i - 1];
      const geometry::ContactPoint& c = w.point[i];
      vehicle::PatchLoad& pl = w.load[i];
      pl.frame = vehicle::MakeContactFrame(
          {w.left, c.lateral_arm_m, c.rolling_radius_m, c.contact_angle_rad}, row.roll_rad,
          r.yaw_rad());
      pl.gap_m = c.gap_m;
      pl.ridge_m = c.ridge_m;
      bool conformal = false;
      pl.compliance_m_per_n23 =
          vehicle::PatchHertz(c.rolling_radius_m, c.contact_angle_rad, c.wheel_transverse_radius_m,
                              c.rail_transverse_radius_m, 1.0, m.youngs_pa, m.poisson, &conformal)
              .patch.approach_m;
      w.creep[i] = vehicle::ExactCreepages(pl.frame, motion);
      if (w.non_hertz) w.separation[i] = g.CalcPatchSeparation(row, w.left, k);
    }
    if (auto e = Press(m, r.vertical_load_n(), &field, &w)) return e;
  }
  // The elastic approaches lower each wheel by its own: the axle drops by their mean and rolls
  // by their difference over the distance between the wheels' closest contacts.
  const Wheel &l = wheels[0], &rt = wheels[1];
  const double span = row.left.main.lateral_arm_m + row.right.main.lateral_arm_m;
  response->set_roll_rad(row.roll_rad - (l.approach_m - rt.approach_m) / span);
  response->set_vertical_m(row.vertical_m - centre.vertical_m -
                           0.5 * (l.approach_m + rt.approach_m));
  response->set_pitch_rate_rad_per_s(omega);
  Output(l, r.shift_m(), response->mutable_left());
  Output(rt, r.shift_m(), response->mutable_right());
  return std::nullopt;
}

}  // namespace

Status EvaluateWheelsetContact(const v1::EvaluateWheelsetContactRequest& request,
                               const ProfileLookup& lookup,
                               v1::EvaluateWheelsetContactResponse* response) {
  return Status::FromFieldError(Evaluate(request, lookup, response));
}

}  // namespace wheelwear::api
