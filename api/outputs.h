// What the CLI's outputs of a job (summary.json, the profile files, the plots) need beyond the
// job's messages: the case as its defaults resolved, and the physics' names and measures of what
// the messages carry. With these the CLI writes a local run and a fetched job from the same
// messages, so their files are the same.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "api/jobspec.h"
#include "base/status.h"
#include "wheelwear/v1/job.pb.h"

namespace wheelwear::simulation {
struct Case;
}

namespace wheelwear::api {

// A case as it runs: the names and values its spec's defaults resolved to.
struct CaseFacts {
  std::string wheel_profile;  // the case's wheel and rail profiles
  std::string rail_profile;
  std::string wheel_profiles[4];  // each wheel's own (LF, RF, LR, RR)
  std::string rail_profiles[2];   // left, right
  double wheel_radii_m[4] = {};
  double speed_m_per_s = 0;
  int fra_class = 0;
  double amplitude_multiplier = 0;
  std::string alignment_scale;  // "thesis-runs" or "as-printed"
  std::uint64_t seed = 0;
  double time_step_s = 0;
  double geometry_refresh_interval_s = 0;
  int contact_patches_per_wheel = 0;
  std::string contact_model;  // "hertz" or "kik-piotrowski"
  bool dynamics_only = false;
  // The wear law and its settings (wear runs).
  std::string driving_law;
  double scale_factor = 0;
  double wear_index_m2_per_n = 0;  // 0 when the scale factor sets the wear instead
  double update_threshold_m3 = 0;
  // A life's operating cases, their shares as fractions of the mileage.
  struct OperatingCase {
    std::string name;
    double share = 0;
    bool full_load = false;
    double speed_m_per_s = 0;
    double friction_coefficient = 0;
    double time_step_s = 0;
  };
  std::vector<OperatingCase> operating_cases;
  double life_target_distance_m = 0;  // a life's target mileage (0: not a life)
  // Where the new front wheelset's left flange starts to touch (the lateral plot's reference).
  double flange_contact_onset_m = 0;
};

// The spec validated and resolved, its profiles the built-ins and what `find` gives (errors name
// the field, as ToCase's).
Status DescribeCase(const wheelwear::v1::JobSpec& spec, const ProfileFinder& find, CaseFacts* out);

// A case's wheels measured as the case gauges them (each against its own new profile, with the
// case's measure settings) and against its life's limits: `watch` and `history --measures`.
class WheelGauge {
 public:
  // The spec validated and resolved, as DescribeCase's.
  static Status Make(const wheelwear::v1::JobSpec& spec, const ProfileFinder& find,
                     std::unique_ptr<WheelGauge>* out);
  ~WheelGauge();

  // A snapshot's profile measured; false where it cannot be (a profile worn past its gauge
  // points).
  bool Measure(const wheelwear::v1::ProfileSnapshot& s, wheelwear::v1::WheelMeasures* out) const;

  // The measure nearest its life limit, as a distance to it; none when the case sets no limits.
  struct Margin {
    std::string measure;  // "sh", "sd", ...
    double value_m = 0, limit_m = 0, margin_m = 0;
  };
  std::optional<Margin> NearestLimit(const wheelwear::v1::WheelMeasures& m) const;

 private:
  explicit WheelGauge(std::unique_ptr<const simulation::Case> c);
  std::unique_ptr<const simulation::Case> case_;
};

// A wear law's name in the outputs: "work", "archard", "usfd".
std::string WearLawName(wheelwear::v1::WearLaw law);

// The maintenance measures' names in the outputs (sh_m, sd_m, qr_m, hollow_m,
// vertical_flange_m), and a message's values in that order.
std::span<const char* const> MeasureKeys();
std::vector<double> MeasureValues(const wheelwear::v1::WheelMeasures& m);

// A snapshot's profile as the engine names it ("LF-3", or a life's "LF-1200km").
wheelwear::v1::Profile SnapshotProfile(const wheelwear::v1::ProfileSnapshot& s, bool life);

// The worn depth at each of `worn`'s points: its height above `before` (interpolated there).
std::vector<double> WornDepthM(const wheelwear::v1::ProfileSnapshot& before,
                               const wheelwear::v1::ProfileSnapshot& worn);

}  // namespace wheelwear::api
