// The driver: one case, from resolved profiles and SI settings to its result, reporting progress
// through a callback. Knows nothing of the service (docs/model.md).
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "sim/geometry/wheelset_geometry.h"
#include "sim/profile/measures.h"
#include "sim/profile/profile.h"
#include "sim/simulation/life_settings.h"
#include "sim/track/alignment.h"
#include "sim/track/route.h"
#include "sim/vehicle/dynamics.h"
#include "sim/wear/wheel_wear.h"

namespace wheelwear::simulation {

struct Case {
  profile::Profile wheel;  // the new wheel of every wheel without its own
  // Each wheel's own new profile, LF, RF, LR, RR (measured wheels differ); no points: `wheel`.
  // A wheel is gauged and measured, and its wear is laid, on its new profile (NewWheel).
  profile::Profile own_wheels[4];
  // Each wheel's own rolling radius at its taping line, LF, RF, LR, RR (0: the track's).
  double own_radii_m[4] = {0, 0, 0, 0};
  // Worn profiles to start from instead, LF, RF, LR, RR (no points: the new one); a life case's
  // steps. They must lie on their new wheel's wear grid (the profiles a run's wear makes do).
  profile::Profile start_wheels[4];
  profile::Profile rail;        // the left rail, and the right one unless right_rail has points
  profile::Profile right_rail;  // in its own frame, as every profile (the geometry mirrors it)
  geometry::TrackSetup track;
  geometry::GeometryOptions geometry;
  vehicle::HalfCarSetup vehicle;
  // The line run (curves, cant, speeds, friction), with the alignment on top; without
  // segments, tangent track at vehicle.speed_m_per_s and vehicle.friction_coefficient.
  track::RouteSpec route;
  track::AlignmentSpec alignment;
  // A measured alignment instead of the random one of `alignment` (its run-in kept).
  track::MeasuredTrack measured;
  vehicle::DynamicsOptions dynamics;
  bool dynamics_only = true;
  wear::WearLaw wear;
  // How each wheel's measures are read (its family's gauges, from its new profile's back face:
  // docs/model.md, "Wheel measures"), LF, RF, LR, RR.
  profile::MeasureSettings measures[4];
  int wear_grid_nx = 20;  // FASTSIM with local outputs, once per accepted step and wheel
  int wear_grid_ny = 20;
  // A wheelset's contact table is rebuilt at most this often after its profiles change (0: after
  // every change, as the thesis). An update removes a few micrometres; meanwhile the wear goes on
  // accumulating on the new profile.
  double geometry_refresh_interval_s = 0.05;
  // A life case (life.h: RunLife) rather than one run; RunCase ignores it.
  std::optional<LifeSettings> life;
};

// The name of a wheel's profile after its `sequence`-th change in a run: "LF-3".
std::string RunProfileName(int wheel, int sequence);

// A wheel's nominal rolling radius at its taping line (w: vehicle::Wheel, LF, RF, LR, RR): its
// own, or the track's for its side.
double NominalRadiusM(const Case& c, int w);

// Wheel w's new profile (its own, or the case's wheel), and the rail under one side's wheels.
const profile::Profile& NewWheel(const Case& c, int w);
const profile::Profile& RailOf(const Case& c, bool left);

// Wheel w's measures of profile `p` (one of its worn states), gauged as the wheel is and the
// hollow taken against its new profile; empty on success, else why it cannot be measured.
std::optional<std::string> MeasureWheel(const Case& c, int w, const profile::Profile& p,
                                        profile::WheelMeasures* out);

// Wheelset ws's contact geometry (0 front, 1 rear) from its new wheels, their radii and the
// rails.
geometry::WheelsetGeometry NewWheelsetGeometry(const Case& c, int ws,
                                               const geometry::GeometryOptions& options);

// One law's wear of a wheel over a run (docs/model.md, "Wear laws"): every law is accumulated
// from the same contacts, whichever drives the profile updates.
struct LawWear {
  double volume_m3 = 0;  // over the run, the distance amplification included
  // Per kilometre actually run (the volume over distance x amplification).
  double volume_mm3_per_km = 0;
  double max_depth_mm_per_10000km = 0;
  std::vector<double> depth_m;            // normal to the surface, along WheelResult::wear_grid_y_m
  std::vector<double> element_volume_m3;  // the same wear as volume per profile element
  std::vector<double> depth_mm_per_10000km;  // depth_m per distance actually run
};

// One wheel's wear figures (thesis 4.25-4.33, Fig. 38).
struct WheelResult {
  double volume_m3 = 0;                   // Q
  double work_j = 0;                      // contact work (4.21)
  double sliding_distance_m = 0;          // D (4.30)
  double wear_rate_m3_per_s = 0;          // (4.31)
  double wear_rate_m3_per_m_sliding = 0;  // (4.32)
  double wear_rate_m3_per_m = 0;          // (4.33), per distance run
  double relative_wear_rate = 0;          // (4.33) in in^3/in, as Fig. 38
  int profile_changes = 0;
  // The final profile's measures (Sh, Sd, qR, hollow against the new profile), and the new
  // one's; absent when the profile cannot be measured (no flange).
  std::optional<profile::WheelMeasures> measures, new_measures;
  LawWear laws[wear::kWearLawCount];  // index wear::WearLawKind
  std::vector<double> wear_grid_y_m;  // the profile elements the depths are given on
  // The contact patch's lateral semi-axis as it lies across the profile (b cos delta), weighted
  // by the contact work: the width below which a life step's depth is smoothed.
  double mean_patch_half_width_m = 0;
};

// A wheel's profile at one moment: sequence 0 is the new profile, then one per change.
struct ProfileSnapshot {
  int wheel = 0;  // vehicle::Wheel
  int sequence = 0;
  double simulated_time_s = 0;
  double distance_m = 0;
  double wear_volume_m3 = 0;  // removed up to this snapshot
  profile::Profile profile;
};

// What a run did on one segment of its route (the truck centre's position decides).
struct SegmentResult {
  double start_m = 0, end_m = 0, radius_m = 0;
  track::CurveDirection direction = track::CurveDirection::kTangent;
  double time_s = 0;
  double flange_contact_time_fraction[4] = {0, 0, 0, 0};  // LF, RF, LR, RR
  double volume_m3[4] = {0, 0, 0, 0};
  double mean_angle_of_attack_rad[2] = {0, 0};  // front, rear
  double max_abs_angle_of_attack_rad[2] = {0, 0};
};

// How a run or a life ended: to its end, or stopped early (a flange climb, a conformal
// contact, a cancellation, a life's limit on its steps) with the reason.
enum class Outcome { kCompleted, kStopped };
// The API's Result.status: "completed" or "stopped".
const char* OutcomeName(Outcome o);

struct CaseResult {
  Outcome outcome = Outcome::kStopped;
  std::string reason;  // why it stopped
  bool completed() const { return outcome == Outcome::kCompleted; }
  vehicle::DynamicsSummary summary;
  vehicle::TimeHistory history;
  WheelResult wheels[4];                   // LF, RF, LR, RR (wear runs)
  std::vector<ProfileSnapshot> snapshots;  // every profile of every wheel, in order
  std::vector<SegmentResult> segments;     // route cases: one per segment
};

// The state of a run at the end of one accepted step, from which RunCase goes on exactly as the
// run it was taken from would have (the daemon's checkpoints: resuming after a crash without
// computing again what was computed).
// The wheel profiles (left, right) each wheelset's contact table was built from (no points: the
// case's new wheel), when, and the wheelsets whose profiles changed since (bit 0 front, bit 1
// rear).
struct TableState {
  profile::Profile wheels[2][2];
  double rebuilt_s[2] = {-1e30, -1e30};
  int stale = 0;
};

struct Checkpoint {
  vehicle::DynamicsRun::Saved dynamics;  // its step counts the accepted steps
  bool wear = false;                     // the rest is for wear runs
  wear::WheelWear::State wheels[4];
  double sliding_distance_m[4] = {0, 0, 0, 0};
  // Each wheel's volume per element under each law (index wheel * kWearLawCount + law), and
  // its work-weighted patch width sums (b x work, work).
  std::vector<double> law_volume_m3[4 * wear::kWearLawCount];
  double patch_width_sums[4][2] = {};
  TableState tables;
  // The per-segment sums behind CaseResult::segments (route cases).
  std::vector<double> segment_sums;
};

using CheckpointCallback = std::function<void(const Checkpoint&)>;

struct Checkpointing {
  // Asked after each progress report (with the simulated time) whether to save one now, also
  // after the report that cancelled the run.
  std::function<bool(double simulated_time_s)> due;
  CheckpointCallback save;
  // Goes on from this checkpoint of the same case instead of starting at rest; snapshots and
  // progress before it are not made again (CaseResult::snapshots holds only the later ones).
  const Checkpoint* resume = nullptr;
};

// Called every `progress_interval_s` of simulated time with the fraction done; returning false
// cancels the run (it then stops with reason "cancelled").
using ProgressCallback = std::function<bool(double simulated_time_s, double fraction)>;

// Called for each profile snapshot as it is taken (the daemon streams them).
using SnapshotCallback = std::function<void(const ProfileSnapshot&)>;

// Checkpoints are saved right after progress reports, when `checkpointing.due` says so.
CaseResult RunCase(const Case& c, const ProgressCallback& progress = {},
                   double progress_interval_s = 0.5, const SnapshotCallback& snapshot = {},
                   const Checkpointing& checkpointing = {});

}  // namespace wheelwear::simulation
