#include "sim/simulation/simulation.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "sim/contact/fastsim.h"
#include "sim/core/units.h"

namespace wheelwear::simulation {
namespace {

// The wear process of section 5.1 (Fig. 33) around the dynamics of every accepted step.
class WearProcess {
 public:
  // From the new profiles, or from a checkpoint's state (no snapshot of the new ones then).
  WearProcess(const Case& c, geometry::WheelsetGeometry* front, geometry::WheelsetGeometry* rear,
              CaseResult* result, const SnapshotCallback& callback, const Checkpoint* resume)
      : c_(c),
        geometry_{front, rear},
        fastsim_(c.wear_grid_nx, c.wear_grid_ny),
        field_(c.wear_grid_nx, c.wear_grid_ny),
        result_(result),
        callback_(callback) {
    for (int w = 0; w < 4; ++w) {
      wheels_[w] = std::make_unique<wear::WheelWear>(NewWheel(c, w), c.wear, c.geometry.smoothing);
      // Physical wear keeps to the rail head's sharpest radius (docs/model.md, "Worn profiles
      // stay conformal"); the thesis' scale factor mode keeps the update its presets were
      // calibrated with.
      const bool left = w == vehicle::kLeftFront || w == vehicle::kLeftRear;
      head_radius_m_[w] =
          c.wear.scale_factor > 0 ? 0.0 : wear::SharpestHeadRadiusM(RailOf(c, left));
      for (auto& v : law_volume_[w]) v.assign(wheels_[w]->grid().size(), 0.0);
      if (resume == nullptr) {
        if (!c.start_wheels[w].y_m.empty()) {
          wear::WheelWear::State start = wheels_[w]->state();
          start.profile = c.start_wheels[w];
          wheels_[w]->Restore(start);
        }
        Snapshot(w, 0, 0.0, 0.0);
      } else {
        wheels_[w]->Restore(resume->wheels[w]);
        result_->wheels[w].sliding_distance_m = resume->sliding_distance_m[w];
        for (int k = 0; k < wear::kWearLawCount; ++k) {
          const auto& v = resume->law_volume_m3[w * wear::kWearLawCount + k];
          if (v.size() == law_volume_[w][k].size()) law_volume_[w][k] = v;
        }
        patch_width_[w][0] = resume->patch_width_sums[w][0];
        patch_width_[w][1] = resume->patch_width_sums[w][1];
      }
    }
  }

  const profile::Profile& profile(int w) const { return wheels_[w]->profile(); }
  double volume_m3(int w) const { return wheels_[w]->accumulated_volume_m3(); }
  void Save(Checkpoint* cp) const {
    cp->wear = true;
    for (int w = 0; w < 4; ++w) {
      cp->wheels[w] = wheels_[w]->state();
      cp->sliding_distance_m[w] = result_->wheels[w].sliding_distance_m;
      for (int k = 0; k < wear::kWearLawCount; ++k) {
        cp->law_volume_m3[w * wear::kWearLawCount + k] = law_volume_[w][k];
      }
      cp->patch_width_sums[w][0] = patch_width_[w][0];
      cp->patch_width_sums[w][1] = patch_width_[w][1];
    }
  }

  // One patch's wear over the step: FASTSIM's work in its strips, every law's volume.
  void AccumulatePatch(int w, bool right, const vehicle::WheelContact& wc, double speed_m_per_s,
                       double ds) {
    contact::FastsimInput in;
    in.a_m = wc.a_m;
    in.b_m = wc.b_m;
    in.normal_force_n = wc.normal_force_n;
    in.friction_coefficient = wc.friction_coefficient;
    in.creep_x = wc.creep_x;
    in.creep_y = wc.creep_y;
    in.spin_per_m = wc.spin_per_m;
    in.shear_modulus_pa = c_.vehicle.material.shear_modulus_pa();
    in.poisson_ratio = c_.vehicle.material.poisson_ratio;
    in.correction = c_.vehicle.fastsim_correction;
    if (wc.kp_a != nullptr) {
      // The non-Hertzian patch at the wear grid, its own pressure carrying the wear and reading
      // Archard's map.
      contact::BlendStripPatches(*wc.kp_a, *wc.kp_b, wc.kp_t, wc.normal_force_n, fastsim_.ny(),
                                 &strips_);
      contact::StripPatchInput on = contact::OnPatch(in, strips_);
      on.rolling_rate_per_m = 1.0 / NominalRadiusM(c_, w);  // Omega / V to within the creepage
      fastsim_.CalcField(on, &field_);
      contact::StripPressure(strips_, field_, &pressure_);
      wear::StripVolumeRates(c_.wear, in, field_, pressure_, speed_m_per_s, &rates_, &pressure_);
    } else {
      fastsim_.CalcField(in, &field_);
      wear::PatchPressure(in, field_, &pressure_);
      wear::StripVolumeRates(c_.wear, in, field_, pressure_, speed_m_per_s, &rates_);
    }
    // The contact work of the step, K-hat applied (4.18): the strips add up to (4.7).
    double work = 0;
    for (const double sw : field_.strip_work_n) work += sw > 0 ? field_.k_hat * sw * ds : 0.0;
    const auto driving = static_cast<size_t>(c_.wear.driving);
    wheels_[w]->AccumulateVolume(wc.wheel_y_m, wc.contact_angle_rad, right, field_.strip_y_m,
                                 rates_[driving], ds, work);
    for (size_t k = 0; k < rates_.size(); ++k) {
      wheels_[w]->grid().Map(wc.wheel_y_m, wc.contact_angle_rad, right, field_.strip_y_m, rates_[k],
                             ds, &law_volume_[w][k]);
    }
    patch_width_[w][0] += wc.b_m * std::cos(wc.contact_angle_rad) * work;
    patch_width_[w][1] += work;
  }

  // After the step that led to `s` (time t, distance rolled in the step ds). Returns the
  // wheelsets whose profiles changed (bit 0 front, bit 1 rear).
  int Accumulate(const vehicle::Snapshot& s, double t, double ds) {
    const double distance = s.distance_m;
    int changed = 0;
    for (int w = 0; w < 4; ++w) {
      WheelResult& r = result_->wheels[w];
      const bool right = w == vehicle::kRightFront || w == vehicle::kRightRear;
      // Every patch's work goes to its own place on the profile; the sliding distance (4.28)-(4.30)
      // is the patches' rigid slip weighted by their shares of the wheel's load.
      double load = 0, slip = 0;
      int loaded = 0;
      const vehicle::WheelContact* one = &s.wheels[static_cast<size_t>(w)];
      for (int k = 0; k < s.patch_count[static_cast<size_t>(w)]; ++k) {
        const vehicle::WheelContact& wc = s.patch(w, k);
        if (!(wc.normal_force_n > 0)) continue;
        ++loaded;
        one = &wc;
        load += wc.normal_force_n;
        slip += wc.normal_force_n * std::hypot(wc.creep_x, wc.creep_y);
        if (wc.a_m > 0) AccumulatePatch(w, right, wc, s.speed_m_per_s, ds);
      }
      if (loaded > 1) {
        r.sliding_distance_m += slip / load * ds;
      } else {
        r.sliding_distance_m += std::hypot(one->creep_x, one->creep_y) * ds;  // (4.28)-(4.30)
      }
      if (wheels_[w]->ready()) {
        const profile::Profile& worn =
            wheels_[w]->Update(NominalRadiusM(c_, w), -1, head_radius_m_[w]);
        geometry_[w / 2]->SetWheel(!right, worn);
        changed |= 1 << (w / 2);
        Snapshot(w, wheels_[w]->profile_changes(), t, distance);
      }
    }
    return changed;
  }

  void Finish(double t, double distance) {
    for (int w = 0; w < 4; ++w) {
      WheelResult& r = result_->wheels[w];
      r.volume_m3 = wheels_[w]->accumulated_volume_m3();
      r.work_j = wheels_[w]->work_j();
      r.profile_changes = wheels_[w]->profile_changes();
      if (t > 0) r.wear_rate_m3_per_s = r.volume_m3 / t;  // (4.31)
      if (r.sliding_distance_m > 0) {
        r.wear_rate_m3_per_m_sliding = r.volume_m3 / r.sliding_distance_m;
      }
      if (distance > 0) r.wear_rate_m3_per_m = r.volume_m3 / distance;  // (4.33)
      r.relative_wear_rate = r.wear_rate_m3_per_m / units::kCubicMetrePerCubicInch *
                             units::kMetrePerInch;  // in^3/in, as Fig. 38
      // Every law's wear, per km actually run and along the profile.
      const double km = distance * c_.wear.distance_amplification / 1e3;
      const double r0 = NominalRadiusM(c_, w);
      const wear::WearGrid& grid = wheels_[w]->grid();
      r.wear_grid_y_m.resize(grid.size());
      for (size_t i = 0; i < grid.size(); ++i) r.wear_grid_y_m[i] = grid.y_m(i);
      for (int k = 0; k < wear::kWearLawCount; ++k) {
        LawWear& lw = r.laws[k];
        lw.volume_m3 = 0;
        for (const double v : law_volume_[w][k]) lw.volume_m3 += v;
        lw.element_volume_m3 = law_volume_[w][k];
        lw.depth_m =
            grid.Depth(wheels_[w]->profile(), wheels_[w]->smoothing(), law_volume_[w][k], r0);
        lw.volume_mm3_per_km = km > 0 ? lw.volume_m3 * 1e9 / km : 0.0;
        const double per_10000km = km > 0 ? 1e3 / km * 1e4 : 0.0;  // m per run to mm per 10^4 km
        lw.depth_mm_per_10000km.resize(lw.depth_m.size());
        lw.max_depth_mm_per_10000km = 0;
        for (size_t i = 0; i < lw.depth_m.size(); ++i) {
          lw.depth_mm_per_10000km[i] = lw.depth_m[i] * per_10000km;
          lw.max_depth_mm_per_10000km =
              std::max(lw.max_depth_mm_per_10000km, lw.depth_mm_per_10000km[i]);
        }
      }
      if (patch_width_[w][1] > 0) {
        r.mean_patch_half_width_m = patch_width_[w][0] / patch_width_[w][1];
      }
      profile::WheelMeasures m;
      if (!MeasureWheel(c_, w, NewWheel(c_, w), &m)) r.new_measures = m;
      if (!MeasureWheel(c_, w, wheels_[w]->profile(), &m)) r.measures = m;
    }
  }

 private:
  void Snapshot(int w, int sequence, double t, double distance) {
    ProfileSnapshot s;
    s.wheel = w;
    s.sequence = sequence;
    s.simulated_time_s = t;
    s.distance_m = distance;
    s.wear_volume_m3 = wheels_[w]->removed_volume_m3();
    s.profile = wheels_[w]->profile();
    s.profile.name = RunProfileName(w, sequence);
    if (callback_) callback_(s);
    result_->snapshots.push_back(std::move(s));
  }

  const Case& c_;
  geometry::WheelsetGeometry* geometry_[2];
  contact::Fastsim fastsim_;
  contact::FastsimField field_;
  std::vector<double> pressure_;
  contact::StripPatch strips_;  // a non-Hertzian patch at the wear grid, reused
  wear::StripRates rates_;
  std::unique_ptr<wear::WheelWear> wheels_[4];
  std::vector<double> law_volume_[4][wear::kWearLawCount];  // per element, over the run
  double patch_width_[4][2] = {};                           // b x work, work
  double head_radius_m_[4] = {};  // the sharpest radius of each wheel's rail head; 0: unbounded
  CaseResult* result_;
  const SnapshotCallback& callback_;
};

// The per-segment sums of a route run, per step: steps, flange-contact steps of each wheel,
// wear volume of each wheel, angle of attack sums and extremes of each wheelset.
class SegmentSums {
 public:
  static constexpr size_t kSteps = 0, kFlange = 1, kVolume = 5, kAoaSum = 9, kAoaMax = 11,
                          kPerSegment = 13;
  SegmentSums(const track::Route* route, std::vector<double>* sums) : route_(route), sums_(sums) {
    if (route_ != nullptr && sums_->empty()) {
      sums_->assign(kPerSegment * static_cast<size_t>(route_->segment_count()), 0.0);
    }
  }
  // After a step: `s` its end state; volumes the wheels' accumulated wear volumes.
  void Add(const vehicle::Snapshot& s, const double* volumes) {
    if (route_ == nullptr) return;
    const int i = route_->SegmentAt(s.distance_m);
    if (i < 0 || static_cast<size_t>(i) >= static_cast<size_t>(route_->segment_count())) return;
    double* q = sums_->data() + kPerSegment * static_cast<size_t>(i);
    q[kSteps] += 1;
    for (size_t w = 0; w < 4; ++w) {
      if (s.flange_contact(static_cast<int>(w))) q[kFlange + w] += 1;
      if (volumes != nullptr) {
        q[kVolume + w] += volumes[w] - last_volume_[w];
        last_volume_[w] = volumes[w];
      }
    }
    const double aoa[2] = {s.angle_of_attack_front_rad, s.angle_of_attack_rear_rad};
    for (size_t k = 0; k < 2; ++k) {
      q[kAoaSum + k] += aoa[k];
      q[kAoaMax + k] = std::max(q[kAoaMax + k], std::abs(aoa[k]));
    }
  }
  void set_last_volumes(const double* volumes) {
    for (size_t w = 0; w < 4; ++w) last_volume_[w] = volumes[w];
  }
  std::vector<SegmentResult> Results(double time_step_s) const {
    std::vector<SegmentResult> out;
    if (route_ == nullptr) return out;
    for (int i = 0; i < route_->segment_count(); ++i) {
      const double* q = sums_->data() + kPerSegment * static_cast<size_t>(i);
      SegmentResult r;
      r.start_m = route_->segment_start_m(i);
      r.end_m = r.start_m + route_->segment(i).length_m;
      r.radius_m = route_->segment(i).radius_m;
      r.direction = route_->segment(i).direction;
      r.time_s = q[kSteps] * time_step_s;
      const double n = std::max(1.0, q[kSteps]);
      for (size_t w = 0; w < 4; ++w) {
        r.flange_contact_time_fraction[w] = q[kFlange + w] / n;
        r.volume_m3[w] = q[kVolume + w];
      }
      for (size_t k = 0; k < 2; ++k) {
        r.mean_angle_of_attack_rad[k] = q[kAoaSum + k] / n;
        r.max_abs_angle_of_attack_rad[k] = q[kAoaMax + k];
      }
      out.push_back(r);
    }
    return out;
  }

 private:
  const track::Route* route_;
  std::vector<double>* sums_;
  double last_volume_[4] = {0, 0, 0, 0};
};

}  // namespace

const char* OutcomeName(Outcome o) { return o == Outcome::kCompleted ? "completed" : "stopped"; }

std::string RunProfileName(int wheel, int sequence) {
  return std::string(vehicle::WheelName(wheel)) + "-" + std::to_string(sequence);
}

double NominalRadiusM(const Case& c, int w) {
  if (c.own_radii_m[w] > 0) return c.own_radii_m[w];
  return (w == vehicle::kRightFront || w == vehicle::kRightRear) ? c.track.right_nominal_radius_m
                                                                 : c.track.left_nominal_radius_m;
}

const profile::Profile& NewWheel(const Case& c, int w) {
  return c.own_wheels[w].y_m.empty() ? c.wheel : c.own_wheels[w];
}

const profile::Profile& RailOf(const Case& c, bool left) {
  return left || c.right_rail.y_m.empty() ? c.rail : c.right_rail;
}

std::optional<std::string> MeasureWheel(const Case& c, int w, const profile::Profile& p,
                                        profile::WheelMeasures* out) {
  return profile::MeasureWheel(p, c.measures[w], out, &NewWheel(c, w));
}

geometry::WheelsetGeometry NewWheelsetGeometry(const Case& c, int ws,
                                               const geometry::GeometryOptions& options) {
  const int left = ws == 0 ? vehicle::kLeftFront : vehicle::kLeftRear;
  const int right = ws == 0 ? vehicle::kRightFront : vehicle::kRightRear;
  geometry::TrackSetup track = c.track;
  track.left_nominal_radius_m = NominalRadiusM(c, left);
  track.right_nominal_radius_m = NominalRadiusM(c, right);
  return geometry::WheelsetGeometry(NewWheel(c, left), NewWheel(c, right), RailOf(c, true),
                                    RailOf(c, false), track, options);
}

// The rail gauges a run meets, for its tables (docs/model.md, "Gauge along the track"): a
// measured gauge's range over [from_m, to_m] in steps of at most kGaugeStepM, or the case's
// widened by each of the route's widenings; empty where the gauge is the case's throughout.
constexpr double kGaugeStepM = 2e-3;
std::vector<double> GaugesOfRun(double rail_gauge_m, const track::Route& route,
                                const track::Alignment& alignment, double from_m, double to_m) {
  std::vector<double> gauges;
  if (alignment.has_gauge()) {
    const auto [lo, hi] = alignment.GaugeRangeM(from_m, to_m);
    const int n = static_cast<int>(std::ceil((hi - lo) / kGaugeStepM - 1e-9));
    gauges.push_back(lo);
    for (int k = 1; k <= n; ++k) gauges.push_back(lo + (hi - lo) * k / n);
    return gauges;
  }
  const std::vector<double> widenings = route.GaugeWideningsM();
  if (widenings.size() == 1 && widenings[0] == 0) return gauges;
  for (double w : widenings) gauges.push_back(rail_gauge_m + w);
  return gauges;
}

// Each wheelset's tables at the run's gauges, from its geometry as it is now. They reach as much
// further out as the widest gauge lets a wheelset go, and half the largest spacing beyond (the
// lookups between two gauges move each wheel by up to that: GaugeTables).
void MakeGaugeTables(const geometry::WheelsetGeometry& geometry, const std::vector<double>& gauges,
                     geometry::GaugeTables* out) {
  double spacing = 0;
  for (size_t k = 1; k < gauges.size(); ++k) spacing = std::max(spacing, gauges[k] - gauges[k - 1]);
  const double extra =
      std::max(0.0, 0.5 * (gauges.back() - geometry.track().rail_gauge_m)) + 0.5 * spacing;
  out->gauges_m = gauges;
  out->tables.clear();
  for (double g : gauges) out->tables.push_back(geometry.WithRailGauge(g, extra).LazyTable());
}

CaseResult RunCase(const Case& c, const ProgressCallback& progress, double progress_interval_s,
                   const SnapshotCallback& snapshot, const Checkpointing& checkpointing) {
  const Checkpoint* resume = checkpointing.resume;
  const bool resume_wear = resume != nullptr && resume->wear && !c.dynamics_only;
  geometry::GeometryOptions options = c.geometry;
  options.flange_onsets = false;  // informational only; not needed to run
  geometry::WheelsetGeometry front = NewWheelsetGeometry(c, 0, options);
  geometry::WheelsetGeometry rear = NewWheelsetGeometry(c, 1, options);
  geometry::WheelsetGeometry* geometry[2] = {&front, &rear};
  // Resumed: each table is built again from the profiles it was built from.
  TableState state;  // the wheel profiles are kept only to save them
  if (resume_wear) state = resume->tables;
  for (int w = 0; w < 2; ++w) {
    for (int side = 0; side < 2; ++side) {
      // No points: the profile the run starts from.
      const profile::Profile& saved = state.wheels[w][side];
      const profile::Profile& p = saved.y_m.empty() ? c.start_wheels[2 * w + side] : saved;
      if (!p.y_m.empty()) geometry[w]->SetWheel(side == 0, p);
    }
  }
  geometry::ContactTable tables[2] = {front.LazyTable(), rear.LazyTable()};
  const bool on_route = !c.route.segments.empty();
  const track::Route route(
      on_route ? c.route
               : track::TangentRoute(1.0, c.vehicle.speed_m_per_s, c.vehicle.friction_coefficient));
  // The alignment covers both wheelsets' positions over the whole run.
  const double l = c.vehicle.parameters.half_wheelbase_m;
  const double end_m = route.MotionAt(c.dynamics.simulated_time_s).distance_m + l + 5.0;
  track::Alignment alignment = [&] {
    if (!c.measured.distance_m.empty()) {
      return track::Alignment(c.measured, c.alignment.run_in_m, -l - 5.0, end_m);
    }
    if (!route.has_own_irregularity()) return track::Alignment(c.alignment, -l - 5.0, end_m);
    // Segments with their own class or amplitude: one realisation of the case's class at unit
    // amplitude, scaled along the route.
    track::AlignmentSpec unit = c.alignment;
    unit.amplitude_multiplier = 1;
    track::Alignment a(unit, -l - 5.0, end_m);
    a.Scale([&](double s) {
      return route.IrregularityFactor(s, c.alignment.fra_class, c.alignment.amplitude_multiplier,
                                      c.alignment.scale);
    });
    return a;
  }();
  vehicle::HalfCarModel model(c.vehicle, &tables[0], &tables[1], &alignment, &route);
  const std::vector<double> gauges =
      GaugesOfRun(c.track.rail_gauge_m, route, alignment, -l - 5.0, end_m);
  geometry::GaugeTables gauge_tables[2];
  auto make_gauge_tables = [&](int w) {
    if (!gauges.empty()) MakeGaugeTables(*geometry[w], gauges, &gauge_tables[w]);
  };
  make_gauge_tables(0);
  make_gauge_tables(1);
  if (!gauges.empty()) {
    model.SetGaugeTables(&gauge_tables[0], &gauge_tables[1], c.track.rail_gauge_m);
  }
  vehicle::DynamicsRun run(&model, c.dynamics);
  CaseResult result;
  std::unique_ptr<WearProcess> wear;
  if (!c.dynamics_only) {
    wear = std::make_unique<WearProcess>(c, &front, &rear, &result, snapshot,
                                         resume_wear ? resume : nullptr);
    // Profiles changed since their table: the geometry has them for the next rebuild.
    for (int w = 0; w < 2; ++w) {
      if ((state.stale & (1 << w)) == 0) continue;
      geometry[w]->SetWheel(true, wear->profile(2 * w));
      geometry[w]->SetWheel(false, wear->profile(2 * w + 1));
    }
  }
  if (resume != nullptr) run.Resume(resume->dynamics);
  std::vector<double> segment_sums;
  if (on_route && resume != nullptr) segment_sums = resume->segment_sums;
  SegmentSums segments(on_route ? &route : nullptr, &segment_sums);
  double volumes[4] = {0, 0, 0, 0};
  auto read_volumes = [&] {
    for (int w = 0; w < 4; ++w) volumes[w] = wear ? wear->volume_m3(w) : 0.0;
  };
  read_volumes();
  segments.set_last_volumes(volumes);
  const long every = std::max(1L, std::lround(progress_interval_s / c.dynamics.time_step_s));
  const bool saving = checkpointing.due && checkpointing.save;
  bool cancelled = false;
  double distance = run.snapshot().distance_m;
  while (!run.done()) {
    run.Step();
    const double ds = run.snapshot().distance_m - distance;
    distance = run.snapshot().distance_m;
    if (wear) {
      // Once per accepted step: the work of the step just taken, distributed by the contact
      // state at its end; a changed profile rebuilds its wheelset's table and the run goes on.
      state.stale |= wear->Accumulate(run.snapshot(), run.time(), ds);
      bool refreshed = false;
      for (int w = 0; w < 2; ++w) {
        if ((state.stale & (1 << w)) == 0 ||
            run.time() - state.rebuilt_s[w] < c.geometry_refresh_interval_s - 1e-12) {
          continue;
        }
        tables[w] = geometry[w]->LazyTable();
        make_gauge_tables(w);
        state.rebuilt_s[w] = run.time();
        state.stale &= ~(1 << w);
        refreshed = true;
        if (saving) {
          state.wheels[w][0] = wear->profile(2 * w);
          state.wheels[w][1] = wear->profile(2 * w + 1);
        }
      }
      if (refreshed) {
        model.SetTables(&tables[0], &tables[1]);
        run.Refresh();
      }
    }
    read_volumes();
    segments.Add(run.snapshot(), volumes);
    const bool report = run.step() % every == 0;
    if (report && progress && !progress(run.time(), run.time() / c.dynamics.simulated_time_s)) {
      cancelled = true;
    }
    // Also when cancelled: a run stopped by its owner's shutdown goes on from here later.
    if (report && saving && !run.done() && checkpointing.due(run.time())) {
      Checkpoint cp;
      cp.dynamics = run.Save();
      cp.segment_sums = segment_sums;
      if (wear) {
        wear->Save(&cp);
        cp.tables = state;
      }
      checkpointing.save(cp);
    }
    if (cancelled) break;
  }
  result.summary = run.summary();
  result.history = run.history();
  if (wear) wear->Finish(run.time(), run.summary().distance_m);
  result.segments = segments.Results(c.dynamics.time_step_s);
  if (cancelled) {
    result.reason = "cancelled";
  } else if (result.summary.termination == vehicle::Termination::kCompleted) {
    result.outcome = Outcome::kCompleted;
  } else {
    result.reason = result.summary.reason;
  }
  if (progress && !cancelled) progress(run.time(), run.time() / c.dynamics.simulated_time_s);
  return result;
}

}  // namespace wheelwear::simulation
