#include "server/job_runner.h"

#include <algorithm>
#include <chrono>

#include "jobspec/jobspec.h"

namespace wheelwear::server {

JobRunOutcome RunJob(const simulation::Case& c, const JobEventSink& run_sink) {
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
  const simulation::CaseResult r = simulation::RunCase(c, progress, 0.5, snapshot);

  JobRunOutcome out;
  out.cancelled = stopped_by_sink || r.reason == "cancelled";
  // The decimated time history, in chunks small enough for one message each.
  const size_t columns = r.history.columns.size();
  for (size_t row = 0; !out.cancelled && columns > 0 && row < r.history.rows();
       row += kHistoryChunkRows) {
    v1::JobEvent e;
    auto* chunk = e.mutable_history();
    for (const auto& name : r.history.columns) chunk->add_columns(name);
    const size_t end = std::min(r.history.rows(), row + kHistoryChunkRows);
    for (size_t i = row * columns; i < end * columns; ++i) chunk->add_values(r.history.values[i]);
    sink(std::move(e));
  }
  if (!out.cancelled) {
    v1::JobEvent e;
    *e.mutable_result() = jobspec::ToResult(r, !c.dynamics_only);
    out.final_events.push_back(std::move(e));
  }
  v1::JobEvent e;
  e.mutable_state()->set_state(out.cancelled             ? v1::JOB_STATE_CANCELLED
                               : r.status == "completed" ? v1::JOB_STATE_SUCCEEDED
                                                         : v1::JOB_STATE_STOPPED);
  e.mutable_state()->set_reason(out.cancelled ? "cancelled" : r.reason);
  out.final_events.push_back(std::move(e));
  return out;
}

v1::JobState FinalState(const JobRunOutcome& outcome) {
  return outcome.final_events.back().state().state();
}

}  // namespace wheelwear::server
