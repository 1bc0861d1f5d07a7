#include "api/outputs.h"

#include <utility>

#include "api/jobspec.h"
#include "sim/geometry/wheelset_geometry.h"
#include "sim/profile/measures.h"
#include "sim/profile/profile.h"
#include "sim/simulation/life.h"
#include "sim/simulation/simulation.h"

namespace wheelwear::api {

namespace v1 = wheelwear::v1;

Status DescribeCase(const v1::JobSpec& spec, const ProfileFinder& find, CaseFacts* out) {
  simulation::Case c;
  if (auto e = ToCase(spec, BuiltinsThen(find), &c)) return Status::InvalidArgument(*e);
  CaseFacts& f = *out;
  f = {};
  f.wheel_profile = c.wheel.name;
  f.rail_profile = c.rail.name;
  for (int w = 0; w < 4; ++w) {
    f.wheel_profiles[w] = simulation::NewWheel(c, w).name;
    f.wheel_radii_m[w] = simulation::NominalRadiusM(c, w);
  }
  f.rail_profiles[0] = simulation::RailOf(c, true).name;
  f.rail_profiles[1] = simulation::RailOf(c, false).name;
  f.speed_m_per_s = c.vehicle.speed_m_per_s;
  f.fra_class = c.alignment.fra_class;
  f.amplitude_multiplier = c.alignment.amplitude_multiplier;
  f.alignment_scale =
      c.alignment.scale == track::AlignmentScale::kThesisRuns ? "thesis-runs" : "as-printed";
  f.seed = c.alignment.seed;
  f.time_step_s = c.dynamics.time_step_s;
  f.geometry_refresh_interval_s = c.geometry_refresh_interval_s;
  f.contact_patches_per_wheel = c.vehicle.max_patches_per_wheel;
  f.contact_model = c.vehicle.non_hertz ? "kik-piotrowski" : "hertz";
  f.dynamics_only = c.dynamics_only;
  f.driving_law = std::string(wear::WearLawName(c.wear.driving));
  f.scale_factor = c.wear.scale_factor;
  f.wear_index_m2_per_n = c.wear.scale_factor > 0 ? 0.0 : c.wear.wear_index_m2_per_n;
  f.update_threshold_m3 = c.wear.update_threshold_m3;
  if (c.life) {
    f.life_target_distance_m = c.life->target_distance_m;
    const std::vector<double> share = simulation::ShareFractions(c.life->operating_cases);
    for (size_t i = 0; i < c.life->operating_cases.size(); ++i) {
      const simulation::OperatingCase& o = c.life->operating_cases[i];
      const auto& given = spec.life().operating_cases(static_cast<int>(i));
      const auto load = given.has_load() ? given.load() : spec.load();
      f.operating_cases.push_back({o.name, share[i], load == v1::VEHICLE_LOAD_FULL,
                                   o.c->vehicle.speed_m_per_s, o.c->vehicle.friction_coefficient,
                                   o.c->dynamics.time_step_s});
    }
  }
  const geometry::WheelsetGeometry g = simulation::NewWheelsetGeometry(c, 0, c.geometry);
  f.flange_contact_onset_m = g.CalcTable().flange_contact_onset_left_m().value_or(0.0);
  return Status::Ok();
}

Status WheelGauge::Make(const v1::JobSpec& spec, const ProfileFinder& find,
                        std::unique_ptr<WheelGauge>* out) {
  auto c = std::make_unique<simulation::Case>();
  if (auto e = ToCase(spec, BuiltinsThen(find), c.get())) return Status::InvalidArgument(*e);
  out->reset(new WheelGauge(std::move(c)));
  return Status::Ok();
}

WheelGauge::WheelGauge(std::unique_ptr<const simulation::Case> c) : case_(std::move(c)) {}
WheelGauge::~WheelGauge() = default;

bool WheelGauge::Measure(const v1::ProfileSnapshot& s, v1::WheelMeasures* out) const {
  const int w = static_cast<int>(s.wheel()) - 1;
  if (w < 0 || w > 3) return false;
  profile::Profile p = simulation::NewWheel(*case_, w);
  p.y_m.assign(s.y_m().begin(), s.y_m().end());
  p.z_m.assign(s.z_m().begin(), s.z_m().end());
  profile::WheelMeasures m;
  if (simulation::MeasureWheel(*case_, w, p, &m)) return false;
  MeasuresToProto(m, out);
  return true;
}

std::optional<WheelGauge::Margin> WheelGauge::NearestLimit(const v1::WheelMeasures& m) const {
  if (!case_->life) return std::nullopt;
  const auto n = simulation::NearestLimit(case_->life->limits, MeasuresFromProto(m));
  if (!n) return std::nullopt;
  return Margin{n->measure, n->value_m, n->limit_m, n->margin_m};
}

std::string WearLawName(v1::WearLaw law) {
  return std::string(wear::WearLawName(law == v1::WEAR_LAW_ARCHARD ? wear::WearLawKind::kArchard
                                       : law == v1::WEAR_LAW_USFD  ? wear::WearLawKind::kUsfd
                                                                   : wear::WearLawKind::kWork));
}

std::span<const char* const> MeasureKeys() { return profile::kMeasureKeys; }

std::vector<double> MeasureValues(const v1::WheelMeasures& m) {
  const profile::WheelMeasures x = MeasuresFromProto(m);
  std::vector<double> out;
  for (const auto field : profile::kMeasureFields) out.push_back(x.*field);
  return out;
}

v1::Profile SnapshotProfile(const v1::ProfileSnapshot& s, bool life) {
  v1::Profile p;
  const int w = static_cast<int>(s.wheel()) - 1;
  p.set_name(life ? simulation::LifeProfileName(w, s.distance_m())
                  : simulation::RunProfileName(w, static_cast<int>(s.sequence())));
  p.set_kind(v1::PROFILE_KIND_WHEEL);
  *p.mutable_y_m() = s.y_m();
  *p.mutable_z_m() = s.z_m();
  return p;
}

std::vector<double> WornDepthM(const v1::ProfileSnapshot& before, const v1::ProfileSnapshot& worn) {
  std::vector<double> out;
  out.reserve(static_cast<size_t>(worn.y_m_size()));
  const std::span<const double> y(before.y_m().data(), static_cast<size_t>(before.y_m_size()));
  const std::span<const double> z(before.z_m().data(), static_cast<size_t>(before.z_m_size()));
  for (int i = 0; i < worn.y_m_size(); ++i) {
    out.push_back(worn.z_m(i) - profile::HeightAtM(y, z, worn.y_m(i)));
  }
  return out;
}

}  // namespace wheelwear::api
