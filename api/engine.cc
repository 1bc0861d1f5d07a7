#include "api/engine.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>

#include "api/jobspec.h"
#include "base/cores.h"
#include "sim/simulation/life.h"

namespace wheelwear::api {

namespace v1 = wheelwear::v1;

namespace {

template <typename Field>
std::vector<double> Vec(const Field& f) {
  return {f.begin(), f.end()};
}

template <typename Field>
void Set(Field* f, const std::vector<double>& v) {
  f->Assign(v.begin(), v.end());
}

}  // namespace

v1::EngineCheckpoint CheckpointToProto(const simulation::Checkpoint& cp) {
  v1::EngineCheckpoint p;
  const vehicle::DynamicsRun::Saved& d = cp.dynamics;
  p.set_steps(d.step);
  p.mutable_x()->Assign(d.x.begin(), d.x.end());
  p.set_flange_front_steps(d.flange_front);
  p.set_flange_rear_steps(d.flange_rear);
  p.set_slider_angle_rad(d.slider_angle_rad);
  p.set_max_abs_lateral_front_m(d.summary.max_abs_lateral_front_m);
  p.set_max_abs_lateral_rear_m(d.summary.max_abs_lateral_rear_m);
  p.set_flange_contact_time_fraction_front(d.summary.flange_contact_time_fraction_front);
  p.set_flange_contact_time_fraction_rear(d.summary.flange_contact_time_fraction_rear);
  p.set_observed_steps(d.summary.steps);
  p.set_dropped_patch_steps(d.summary.dropped_patch_steps);
  p.set_beyond_validity_steps(d.summary.beyond_validity_steps);
  p.set_simulated_time_s(d.summary.simulated_time_s);
  p.set_distance_m(d.summary.distance_m);
  Set(p.mutable_history_values(), d.history_values);
  Set(p.mutable_segment_sums(), cp.segment_sums);
  if (!cp.wear) return p;
  for (int w = 0; w < 4; ++w) {
    const wear::WheelWear::State& s = cp.wheels[w];
    auto* pw = p.add_wheels();
    Set(pw->mutable_y_m(), s.profile.y_m);
    Set(pw->mutable_z_m(), s.profile.z_m);
    Set(pw->mutable_volume_m3(), s.volume_m3);
    pw->set_pending_volume_m3(s.pending_volume_m3);
    pw->set_work_j(s.work_j);
    pw->set_removed_m3(s.removed_m3);
    pw->set_last_measured_m3(s.last_measured_m3);
    pw->set_changes(s.changes);
    pw->set_sliding_distance_m(cp.sliding_distance_m[w]);
    for (int k = 0; k < wear::kWearLawCount; ++k) {
      const auto& v = cp.law_volume_m3[w * wear::kWearLawCount + k];
      pw->mutable_law_volume_m3()->Add(v.begin(), v.end());
    }
    pw->add_patch_width_sums(cp.patch_width_sums[w][0]);
    pw->add_patch_width_sums(cp.patch_width_sums[w][1]);
  }
  for (const auto& wheelset : cp.tables.wheels) {
    for (const profile::Profile& side : wheelset) {
      auto* t = p.add_table_wheels();
      Set(t->mutable_y_m(), side.y_m);
      Set(t->mutable_z_m(), side.z_m);
    }
  }
  p.add_rebuilt_s(cp.tables.rebuilt_s[0]);
  p.add_rebuilt_s(cp.tables.rebuilt_s[1]);
  p.set_stale(static_cast<std::uint32_t>(cp.tables.stale));
  return p;
}

namespace {

bool RunCheckpointFromProto(const v1::EngineCheckpoint& p, const simulation::Case& c,
                            simulation::Checkpoint* cp) {
  vehicle::DynamicsRun::Saved& d = cp->dynamics;
  if (p.x_size() != static_cast<int>(d.x.size())) return false;
  std::copy(p.x().begin(), p.x().end(), d.x.begin());
  d.step = p.steps();
  d.flange_front = p.flange_front_steps();
  d.flange_rear = p.flange_rear_steps();
  d.slider_angle_rad = p.slider_angle_rad();
  d.summary.max_abs_lateral_front_m = p.max_abs_lateral_front_m();
  d.summary.max_abs_lateral_rear_m = p.max_abs_lateral_rear_m();
  d.summary.flange_contact_time_fraction_front = p.flange_contact_time_fraction_front();
  d.summary.flange_contact_time_fraction_rear = p.flange_contact_time_fraction_rear();
  d.summary.steps = p.observed_steps();
  d.summary.dropped_patch_steps = p.dropped_patch_steps();
  d.summary.beyond_validity_steps = p.beyond_validity_steps();
  d.summary.simulated_time_s = p.simulated_time_s();
  d.summary.distance_m = p.distance_m();
  d.history_values = Vec(p.history_values());
  cp->segment_sums = Vec(p.segment_sums());
  cp->wear = p.wheels_size() > 0;
  if (cp->wear == c.dynamics_only) return false;
  if (!cp->wear) return true;
  if (p.wheels_size() != 4 || p.table_wheels_size() != 4 || p.rebuilt_s_size() != 2) return false;
  for (int w = 0; w < 4; ++w) {
    const auto& pw = p.wheels(w);
    wear::WheelWear::State& s = cp->wheels[w];
    s.profile = simulation::NewWheel(c, w);  // name, kind and source; the points are the worn ones
    s.profile.y_m = Vec(pw.y_m());
    s.profile.z_m = Vec(pw.z_m());
    s.volume_m3 = Vec(pw.volume_m3());
    s.pending_volume_m3 = pw.pending_volume_m3();
    s.work_j = pw.work_j();
    s.removed_m3 = pw.removed_m3();
    s.last_measured_m3 = pw.last_measured_m3();
    s.changes = pw.changes();
    cp->sliding_distance_m[w] = pw.sliding_distance_m();
    // Each law's volumes: as many per law as the wheel has elements (none from older builds).
    const size_t n = s.volume_m3.size();
    if (static_cast<size_t>(pw.law_volume_m3_size()) == n * wear::kWearLawCount) {
      for (size_t k = 0; k < static_cast<size_t>(wear::kWearLawCount); ++k) {
        cp->law_volume_m3[static_cast<size_t>(w) * wear::kWearLawCount + k].assign(
            pw.law_volume_m3().begin() + static_cast<long>(k * n),
            pw.law_volume_m3().begin() + static_cast<long>((k + 1) * n));
      }
    }
    if (pw.patch_width_sums_size() == 2) {
      cp->patch_width_sums[w][0] = pw.patch_width_sums(0);
      cp->patch_width_sums[w][1] = pw.patch_width_sums(1);
    }
    const auto& t = p.table_wheels(w);
    profile::Profile& table = cp->tables.wheels[w / 2][w % 2];
    table = {};  // no points: the case's new wheel
    if (t.y_m_size() > 0) {
      table = simulation::NewWheel(c, w);
      table.y_m = Vec(t.y_m());
      table.z_m = Vec(t.z_m());
    }
  }
  cp->tables.rebuilt_s[0] = p.rebuilt_s(0);
  cp->tables.rebuilt_s[1] = p.rebuilt_s(1);
  cp->tables.stale = static_cast<int>(p.stale());
  return true;
}

// A life's checkpoint for `c`: false when it is not of its samples, or a sample that goes on
// lacks its last step's profiles.
bool LifeCheckpointFromProto(const v1::LifeCheckpoint& p, const simulation::Case& c,
                             simulation::LifeCheckpoint* cp) {
  if (p.samples_size() != c.life->samples) return false;
  cp->samples.assign(static_cast<size_t>(p.samples_size()), std::nullopt);
  for (int i = 0; i < p.samples_size(); ++i) {
    const v1::LifeCheckpoint::Sample& ps = p.samples(i);
    if (!ps.begun()) continue;
    if (ps.limits_size() != 4 || ps.global_error_m_size() != 4) return false;
    if (!ps.ended() && ps.steps_size() == 0) return false;
    simulation::LifeSampleState& s = cp->samples[static_cast<size_t>(i)].emplace();
    s.ended = ps.ended();
    s.next_wear_step_m = ps.next_wear_step_m();
    simulation::LifeSample& k = s.sample;
    k.outcome = ps.stopped() ? simulation::Outcome::kStopped : simulation::Outcome::kCompleted;
    k.reason = ps.reason();
    k.friction_factor = ps.friction_factor();
    k.wear_factor = ps.wear_factor();
    k.runs = static_cast<int>(ps.runs());
    for (const v1::LifeCheckpoint::Step& x : ps.steps()) {
      simulation::LifeStep& step = k.steps.emplace_back(LifeStepFromProto(x.step()));
      step.distance_m = x.distance_m();
      if (x.profiles_size() == 0) continue;
      if (x.profiles_size() != 4) return false;
      for (int w = 0; w < 4; ++w) {
        profile::Profile& q = step.profiles[w];
        q = simulation::NewWheel(c, w);
        q.name = simulation::LifeProfileName(w, step.distance_m);
        q.y_m = Vec(x.profiles(w).y_m());
        q.z_m = Vec(x.profiles(w).z_m());
        if (q.y_m.size() != q.z_m.size() || q.y_m.size() < profile::kMinPoints) return false;
      }
    }
    if (!s.ended && k.steps.back().profiles[0].y_m.empty()) return false;
    for (int w = 0; w < 4; ++w) {
      const v1::LifeCheckpoint::Limit& l = ps.limits(w);
      k.wheels[w] = {l.reached(), l.distance_m(), l.error_m(), l.governing()};
      s.global_error_m[w] = Vec(ps.global_error_m(w).values());
    }
  }
  return true;
}

}  // namespace

v1::EngineCheckpoint CheckpointToProto(const simulation::LifeCheckpoint& cp) {
  v1::EngineCheckpoint p;
  v1::LifeCheckpoint* life = p.mutable_life();
  for (const std::optional<simulation::LifeSampleState>& s : cp.samples) {
    v1::LifeCheckpoint::Sample* ps = life->add_samples();
    if (!s) continue;
    ps->set_begun(true);
    ps->set_ended(s->ended);
    ps->set_next_wear_step_m(s->next_wear_step_m);
    const simulation::LifeSample& k = s->sample;
    ps->set_stopped(!k.completed());
    ps->set_reason(k.reason);
    ps->set_friction_factor(k.friction_factor);
    ps->set_wear_factor(k.wear_factor);
    ps->set_runs(static_cast<std::uint32_t>(k.runs));
    for (const simulation::LifeStep& step : k.steps) {
      v1::LifeCheckpoint::Step* x = ps->add_steps();
      *x->mutable_step() = ToLifeStep(step);
      x->set_distance_m(step.distance_m);
      if (step.profiles[0].y_m.empty()) continue;
      for (const profile::Profile& q : step.profiles) {
        auto* points = x->add_profiles();
        Set(points->mutable_y_m(), q.y_m);
        Set(points->mutable_z_m(), q.z_m);
      }
    }
    for (int w = 0; w < 4; ++w) {
      v1::LifeCheckpoint::Limit* l = ps->add_limits();
      l->set_reached(k.wheels[w].reached);
      l->set_distance_m(k.wheels[w].distance_m);
      l->set_error_m(k.wheels[w].error_m);
      l->set_governing(k.wheels[w].governing);
      Set(ps->add_global_error_m()->mutable_values(), s->global_error_m[w]);
    }
  }
  if (!cp.samples.empty() && cp.samples[0] && !cp.samples[0]->sample.steps.empty()) {
    p.set_distance_m(cp.samples[0]->sample.steps.back().distance_m);
  }
  return p;
}

bool CheckpointFromProto(const v1::EngineCheckpoint& p, const simulation::Case& c,
                         EngineState* state) {
  // A life's checkpoint fits a life case only, and a run's a case's run.
  if (p.has_life() != c.life.has_value()) return false;
  if (c.life) {
    return LifeCheckpointFromProto(p.life(), c, &state->emplace<simulation::LifeCheckpoint>());
  }
  return RunCheckpointFromProto(p, c, &state->emplace<simulation::Checkpoint>());
}

std::string CheckpointPlace(const v1::EngineCheckpoint& p) {
  char text[64];
  if (p.has_life()) {
    std::snprintf(text, sizeof text, "%.0f km", p.distance_m() / 1e3);
  } else {
    std::snprintf(text, sizeof text, "t = %.3f s", p.simulated_time_s());
  }
  return text;
}

std::function<bool()> CheckpointEvery(std::chrono::milliseconds interval, const bool* force) {
  return [interval, force, last = std::chrono::steady_clock::now()]() mutable {
    const auto now = std::chrono::steady_clock::now();
    if ((force == nullptr || !*force) && now - last < interval) return false;
    last = now;
    return true;
  };
}

namespace {

// The decimated time history, in chunks small enough for one message each.
void SendHistory(const simulation::CaseResult& r, const std::function<bool(v1::JobEvent)>& sink) {
  const size_t columns = r.history.columns.size();
  const size_t rows_per_chunk =
      std::max<size_t>(1, kHistoryChunkValues / std::max<size_t>(1, columns));
  for (size_t row = 0; columns > 0 && row < r.history.rows(); row += rows_per_chunk) {
    v1::JobEvent e;
    auto* chunk = e.mutable_history();
    for (const auto& name : r.history.columns) chunk->add_columns(name);
    const size_t end = std::min(r.history.rows(), row + rows_per_chunk);
    for (size_t i = row * columns; i < end * columns; ++i) chunk->add_values(r.history.values[i]);
    // Sent whole even when the sink says stop (a shutdown): the run has ended, and its end
    // follows the history.
    sink(std::move(e));
  }
}

// A wear run's depth along each wheel's profile, in stretches as small as the history's chunks.
void SendWearDepth(const simulation::CaseResult& r, const std::function<bool(v1::JobEvent)>& sink) {
  for (v1::WearDepth& d : ToWearDepth(r, kHistoryChunkValues)) {
    v1::JobEvent e;
    *e.mutable_wear_depth() = std::move(d);
    sink(std::move(e));  // sent whole, as the history
  }
}

// The result (unless cancelled) and the final state change, from the result's status and reason.
void EndEvents(v1::Result result, JobRunOutcome* out) {
  v1::JobEvent e;
  e.mutable_state()->set_state(out->cancelled                   ? v1::JOB_STATE_CANCELLED
                               : result.status() == "completed" ? v1::JOB_STATE_SUCCEEDED
                                                                : v1::JOB_STATE_STOPPED);
  e.mutable_state()->set_reason(out->cancelled ? "cancelled" : result.reason());
  if (!out->cancelled) {
    v1::JobEvent r;
    *r.mutable_result() = std::move(result);
    out->final_events.push_back(std::move(r));
  }
  out->final_events.push_back(std::move(e));
}

// A life case: one progress event and four snapshots per step of the nominal sample (only its,
// so that a run again after a crash makes the same events in the same places), then the result.
// Its checkpoints hold every sample's state (simulation::LifeCheckpoint), taken after a step.
JobRunOutcome RunLifeJob(const simulation::Case& c, const JobEventSink& run_sink,
                         const JobCheckpoints& checkpoints) {
  const auto start = std::chrono::steady_clock::now();
  std::uint64_t run_index = 0;
  bool stopped_by_sink = false;
  auto sink = [&](v1::JobEvent e) {
    e.set_run_index(++run_index);
    if (!run_sink(std::move(e))) stopped_by_sink = true;
  };
  std::uint32_t steps = 0;
  simulation::LifeCheckpointing engine;
  if (checkpoints.resume != nullptr) {
    engine.resume = std::get_if<simulation::LifeCheckpoint>(checkpoints.resume);
    if (engine.resume != nullptr) {
      run_index = checkpoints.resume_run_index;
      const std::optional<simulation::LifeSampleState>& nominal = engine.resume->samples[0];
      steps = nominal ? static_cast<std::uint32_t>(nominal->sample.steps.size()) : 0;
    }
  }
  if (checkpoints.due && checkpoints.save) {
    engine.due = checkpoints.due;
    engine.save = [&](const simulation::LifeCheckpoint& cp) {
      v1::EngineCheckpoint p = CheckpointToProto(cp);
      p.set_run_index(run_index);
      checkpoints.save(std::move(p));
    };
  }
  // The case's threads, but no more than this process' cores: a daemon runs several jobs at once
  // and a Slurm task has its own CPUs. The results do not depend on the threads
  // (tests/unit/life_threads_test.cc).
  simulation::LifeSettings settings = *c.life;
  settings.threads = std::min(settings.threads, base::UsableCores());
  const simulation::LifeResult life = simulation::RunLife(
      c, settings,
      [&](int sample, const simulation::LifeStep& step, double fraction) {
        if (sample != 0) return !stopped_by_sink;
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        v1::JobEvent e;
        auto* p = e.mutable_progress();
        p->set_distance_m(step.distance_m);
        p->set_fraction(fraction);
        p->set_eta_s(fraction > 0 ? wall * (1 - fraction) / fraction : 0);
        // A life's profiles change once per step, every wheel's.
        p->mutable_profile_changes()->set_lf(steps);
        p->mutable_profile_changes()->set_rf(steps);
        p->mutable_profile_changes()->set_lr(steps);
        p->mutable_profile_changes()->set_rr(steps);
        sink(std::move(e));
        for (int w = 0; w < 4; ++w) {
          v1::JobEvent x;
          auto* ps = x.mutable_snapshot();
          ps->set_wheel(static_cast<v1::Wheel>(w + 1));
          ps->set_sequence(steps);
          ps->set_distance_m(step.distance_m);
          ps->set_wear_volume_m3(step.wheels[w].volume_m3);
          ps->mutable_y_m()->Add(step.profiles[w].y_m.begin(), step.profiles[w].y_m.end());
          ps->mutable_z_m()->Add(step.profiles[w].z_m.begin(), step.profiles[w].z_m.end());
          sink(std::move(x));
        }
        ++steps;
        return !stopped_by_sink;
      },
      engine);
  JobRunOutcome out;
  out.cancelled = stopped_by_sink || life.reason == "cancelled";
  EndEvents(ToResult(life), &out);
  return out;
}

}  // namespace

JobRunOutcome RunJob(const simulation::Case& c, const JobEventSink& run_sink,
                     const JobCheckpoints& checkpoints) {
  if (c.life) return RunLifeJob(c, run_sink, checkpoints);
  const auto start = std::chrono::steady_clock::now();
  std::uint64_t run_index = 0;
  auto sink = [&](v1::JobEvent e) {
    e.set_run_index(++run_index);
    return run_sink(std::move(e));
  };
  std::uint32_t changes[4] = {0, 0, 0, 0};
  double reported_t = -1;
  bool stopped_by_sink = false;
  auto progress = [&](double t, double fraction) {
    if (t <= reported_t) return true;  // the end of the run reports its last point again
    reported_t = t;
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    v1::JobEvent e;
    auto* p = e.mutable_progress();
    p->set_simulated_time_s(t);
    p->set_distance_m(t * c.vehicle.speed_m_per_s);
    p->set_fraction(fraction);
    p->set_eta_s(fraction > 0 ? wall * (1 - fraction) / fraction : 0);
    p->mutable_profile_changes()->set_lf(changes[0]);
    p->mutable_profile_changes()->set_rf(changes[1]);
    p->mutable_profile_changes()->set_lr(changes[2]);
    p->mutable_profile_changes()->set_rr(changes[3]);
    if (!sink(std::move(e))) stopped_by_sink = true;
    return !stopped_by_sink;
  };
  auto snapshot = [&](const simulation::ProfileSnapshot& s) {
    changes[s.wheel] = static_cast<std::uint32_t>(s.sequence);
    v1::JobEvent e;
    auto* ps = e.mutable_snapshot();
    ps->set_wheel(static_cast<v1::Wheel>(s.wheel + 1));
    ps->set_sequence(static_cast<std::uint32_t>(s.sequence));
    ps->set_simulated_time_s(s.simulated_time_s);
    ps->set_distance_m(s.distance_m);
    ps->set_wear_volume_m3(s.wear_volume_m3);
    for (double y : s.profile.y_m) ps->add_y_m(y);
    for (double z : s.profile.z_m) ps->add_z_m(z);
    if (!sink(std::move(e))) stopped_by_sink = true;
  };
  simulation::Checkpointing engine;
  const simulation::Checkpoint* resume =
      checkpoints.resume != nullptr ? std::get_if<simulation::Checkpoint>(checkpoints.resume)
                                    : nullptr;
  if (resume != nullptr) {
    engine.resume = resume;
    run_index = checkpoints.resume_run_index;
    reported_t = resume->dynamics.summary.simulated_time_s;
    if (resume->wear) {
      for (int w = 0; w < 4; ++w) {
        changes[w] = static_cast<std::uint32_t>(resume->wheels[w].changes);
      }
    }
  }
  if (checkpoints.due && checkpoints.save) {
    engine.due = [&](double) { return checkpoints.due(); };
    engine.save = [&](const simulation::Checkpoint& cp) {
      v1::EngineCheckpoint p = CheckpointToProto(cp);
      p.set_run_index(run_index);
      checkpoints.save(std::move(p));
    };
  }
  const simulation::CaseResult r = simulation::RunCase(c, progress, 0.5, snapshot, engine);

  JobRunOutcome out;
  out.cancelled = stopped_by_sink || r.reason == "cancelled";
  if (!out.cancelled) {
    SendHistory(r, sink);
    if (!c.dynamics_only) SendWearDepth(r, sink);
  }
  EndEvents(ToResult(r, !c.dynamics_only), &out);
  return out;
}

Status RunSpec(const v1::JobSpec& spec, const ProfileFinder& find, const JobEventSink& sink,
               JobRunOutcome* out) {
  simulation::Case c;
  if (auto e = ToCase(spec, BuiltinsThen(find), &c)) return Status::InvalidArgument(*e);
  *out = RunJob(c, sink);
  return Status::Ok();
}

v1::JobState FinalState(const JobRunOutcome& outcome) {
  return outcome.final_events.back().state().state();
}

}  // namespace wheelwear::api
