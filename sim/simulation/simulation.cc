#include "sim/simulation/simulation.h"

#include <cmath>
#include <memory>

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
      wheels_[w] = std::make_unique<wear::WheelWear>(c.wheel, c.wear, c.geometry.smoothing);
      if (resume == nullptr) {
        Snapshot(w, 0, 0.0, 0.0);
      } else {
        wheels_[w]->Restore(resume->wheels[w]);
        result_->wheels[w].sliding_distance_m = resume->sliding_distance_m[w];
      }
    }
  }

  const profile::Profile& profile(int w) const { return wheels_[w]->profile(); }
  void Save(Checkpoint* cp) const {
    cp->wear = true;
    for (int w = 0; w < 4; ++w) {
      cp->wheels[w] = wheels_[w]->state();
      cp->sliding_distance_m[w] = result_->wheels[w].sliding_distance_m;
    }
  }

  // After the step that led to `s` (time t, distance rolled in the step ds). Returns the
  // wheelsets whose profiles changed (bit 0 front, bit 1 rear).
  int Accumulate(const vehicle::Snapshot& s, double t, double ds) {
    int changed = 0;
    for (int w = 0; w < 4; ++w) {
      const vehicle::WheelContact& wc = s.wheels[static_cast<size_t>(w)];
      WheelResult& r = result_->wheels[w];
      r.sliding_distance_m += std::hypot(wc.creep_x, wc.creep_y) * ds;  // (4.28)-(4.30)
      if (!(wc.normal_force_n > 0) || !(wc.a_m > 0)) continue;
      contact::FastsimInput in;
      in.a_m = wc.a_m;
      in.b_m = wc.b_m;
      in.normal_force_n = wc.normal_force_n;
      in.friction_coefficient = c_.vehicle.friction_coefficient;
      in.creep_x = wc.creep_x;
      in.creep_y = wc.creep_y;
      in.spin_per_m = wc.spin_per_m;
      in.shear_modulus_pa = c_.vehicle.material.shear_modulus_pa();
      in.poisson_ratio = c_.vehicle.material.poisson_ratio;
      fastsim_.CalcField(in, &field_);
      // (4.18): the strips carry K-hat, so that they add up to the global work (4.7).
      for (size_t j = 0; j < field_.strip_work_n.size(); ++j) {
        scaled_[j] = field_.k_hat * field_.strip_work_n[j];
      }
      scaled_.resize(field_.strip_work_n.size());
      const bool right = w == vehicle::kRightFront || w == vehicle::kRightRear;
      wheels_[w]->Accumulate(wc.wheel_y_m, wc.contact_angle_rad, right, field_.strip_y_m, scaled_,
                             ds);
      if (wheels_[w]->ready()) {
        const double r0 = right ? c_.track.right_nominal_radius_m : c_.track.left_nominal_radius_m;
        const profile::Profile& worn = wheels_[w]->Update(r0);
        geometry_[w / 2]->SetWheel(!right, worn);
        changed |= 1 << (w / 2);
        Snapshot(w, wheels_[w]->profile_changes(), t, t * c_.vehicle.speed_m_per_s);
      }
    }
    return changed;
  }

  void Finish(double t) {
    const double distance = t * c_.vehicle.speed_m_per_s;
    for (int w = 0; w < 4; ++w) {
      WheelResult& r = result_->wheels[w];
      r.volume_m3 = wheels_[w]->accumulated_volume_m3();
      r.work_j = wheels_[w]->work_j();
      r.profile_changes = wheels_[w]->profile_changes();
      if (t > 0) r.wear_rate_m3_per_s = r.volume_m3 / t;  // (4.31)
      if (r.sliding_distance_m > 0)
        r.wear_rate_m3_per_m_sliding = r.volume_m3 / r.sliding_distance_m;
      if (distance > 0) r.wear_rate_m3_per_m = r.volume_m3 / distance;  // (4.33)
      r.relative_wear_rate = r.wear_rate_m3_per_m / units::kCubicMetrePerCubicInch *
                             units::kMetrePerInch;  // in^3/in, as Fig. 38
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
    s.profile.name = std::string(vehicle::WheelName(w)) + "-" + std::to_string(sequence);
    if (callback_) callback_(s);
    result_->snapshots.push_back(std::move(s));
  }

  const Case& c_;
  geometry::WheelsetGeometry* geometry_[2];
  contact::Fastsim fastsim_;
  contact::FastsimField field_;
  std::vector<double> scaled_ = std::vector<double>(1000);
  std::unique_ptr<wear::WheelWear> wheels_[4];
  CaseResult* result_;
  const SnapshotCallback& callback_;
};

}  // namespace

CaseResult RunCase(const Case& c, const ProgressCallback& progress, double progress_interval_s,
                   const SnapshotCallback& snapshot, const Checkpointing& checkpointing) {
  const Checkpoint* resume = checkpointing.resume;
  const bool resume_wear = resume != nullptr && resume->wear && !c.dynamics_only;
  geometry::GeometryOptions options = c.geometry;
  options.flange_onsets = false;  // informational only; not needed to run
  geometry::WheelsetGeometry front(c.wheel, c.wheel, c.rail, c.rail, c.track, options);
  geometry::WheelsetGeometry rear(c.wheel, c.wheel, c.rail, c.rail, c.track, options);
  geometry::WheelsetGeometry* geometry[2] = {&front, &rear};
  // Resumed: each table is built again from the profiles it was built from.
  TableState state;  // the wheel profiles are kept only to save them
  if (resume_wear) state = resume->tables;
  for (int w = 0; w < 2; ++w) {
    for (int side = 0; side < 2; ++side) {
      const profile::Profile& p = state.wheels[w][side];
      if (!p.y_m.empty()) geometry[w]->SetWheel(side == 0, p);
    }
  }
  geometry::ContactTable tables[2] = {front.LazyTable(), rear.LazyTable()};
  // The alignment covers both wheelsets' positions over the whole run.
  const double l = c.vehicle.parameters.half_wheelbase_m;
  const track::Alignment alignment(c.alignment, -l - 5.0,
                                   c.vehicle.speed_m_per_s * c.dynamics.simulated_time_s + l + 5.0);
  vehicle::HalfCarModel model(c.vehicle, &tables[0], &tables[1], &alignment);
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
  const long every = std::max(1L, std::lround(progress_interval_s / c.dynamics.time_step_s));
  const bool saving = checkpointing.due && checkpointing.save;
  const double ds = c.vehicle.speed_m_per_s * c.dynamics.time_step_s;
  bool cancelled = false;
  while (!run.done()) {
    run.Step();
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
    const bool report = run.step() % every == 0;
    if (report && progress && !progress(run.time(), run.time() / c.dynamics.simulated_time_s)) {
      cancelled = true;
    }
    // Also when cancelled: a run stopped by its owner's shutdown goes on from here later.
    if (report && saving && !run.done() && checkpointing.due(run.time())) {
      Checkpoint cp;
      cp.dynamics = run.Save();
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
  if (wear) wear->Finish(run.time());
  if (cancelled) {
    result.status = "stopped";
    result.reason = "cancelled";
  } else if (result.summary.termination == vehicle::Termination::kCompleted) {
    result.status = "completed";
  } else {
    result.status = "stopped";
    result.reason = result.summary.reason;
  }
  if (progress && !cancelled) progress(run.time(), run.time() / c.dynamics.simulated_time_s);
  return result;
}

}  // namespace wheelwear::simulation
