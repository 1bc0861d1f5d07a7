#include "api/jobspec.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <sstream>
#include <utility>

#include <google/protobuf/util/json_util.h>

#include "base/read_file.h"
#include "sim/core/constants.h"
#include "sim/core/field_error.h"
#include "sim/profile/builtin.h"

namespace wheelwear::api {
namespace {

// The forces' FASTSIM grid (cells a side) by default where the exact correction applies.
constexpr int kCorrectedForcesGrid = 6;

// A value that proto3 leaves at 0 when unset takes its default.
double Or(double value, double fallback) { return value != 0 ? value : fallback; }
std::uint32_t Or(std::uint32_t value, std::uint32_t fallback) {
  return value != 0 ? value : fallback;
}

// The spec's route over the case's speed and friction, validated; errors name "route.<field>".
std::optional<std::string> ToRouteSpec(const wheelwear::v1::Route& r, double speed_m_per_s,
                                       double friction, track::RouteSpec* out) {
  if (!r.file().empty()) {
    return "route.file: '" + r.file() +
           "' is a file the daemon cannot read: the CLI sends its segments (wheelwear run and "
           "submit read route files beside the case)";
  }
  track::RouteSpec spec;
  spec.speed_m_per_s = speed_m_per_s;
  spec.tread_friction = friction;
  spec.flange_friction = Or(r.flange_friction(), friction);
  spec.cant_base_m = Or(r.cant_base_m(), spec.cant_base_m);
  spec.acceleration_m_per_s2 = Or(r.acceleration_m_per_s2(), spec.acceleration_m_per_s2);
  for (int i = 0; i < r.segments_size(); ++i) {
    const auto& g = r.segments(i);
    if (!wheelwear::v1::CurveDirection_IsValid(g.direction())) {
      return FieldError("route.segments[" + std::to_string(i) + "].direction",
                        "is not a known direction (LEFT or RIGHT; unset on tangent track)",
                        g.direction());
    }
    track::RouteSegment t;
    t.length_m = g.length_m();
    t.radius_m = g.radius_m();
    t.direction =
        g.direction() == wheelwear::v1::CURVE_DIRECTION_LEFT    ? track::CurveDirection::kLeft
        : g.direction() == wheelwear::v1::CURVE_DIRECTION_RIGHT ? track::CurveDirection::kRight
                                                                : track::CurveDirection::kTangent;
    t.cant_m = g.cant_m();
    t.transition_m = g.transition_m();
    t.gauge_widening_m = g.gauge_widening_m();
    t.speed_m_per_s = g.speed_m_per_s();
    t.tread_friction = g.tread_friction();
    t.flange_friction = g.flange_friction();
    t.fra_class = static_cast<int>(std::min<std::uint32_t>(g.fra_class(), 1000));
    if (g.has_amplitude_multiplier()) {
      if (!(g.amplitude_multiplier() >= 0)) {
        return FieldError("route.segments[" + std::to_string(i) + "].amplitude_multiplier",
                          "must be 0 to 10", g.amplitude_multiplier());
      }
      t.amplitude_multiplier = g.amplitude_multiplier();
    }
    spec.segments.push_back(t);
  }
  if (auto e = track::ValidateRoute(spec)) return "route." + *e;
  *out = std::move(spec);
  return std::nullopt;
}

}  // namespace

std::optional<std::string> ResolveProfile(const wheelwear::v1::ProfileRef& ref,
                                          profile::ProfileKind kind, const std::string& field,
                                          const ProfileLookup& lookup, profile::Profile* out) {
  if (ref.has_inline_()) {
    profile::Profile q = ProfileFromProto(ref.inline_(), kind);
    if (q.name.empty()) q.name = field;
    q.source = "inline";
    if (auto e = profile::ValidateProfile(q)) return field + ".inline: " + *e;
    *out = q;
    return std::nullopt;
  }
  if (ref.name().empty()) return field + ": missing (a profile name, or an inline profile)";
  auto p = lookup(ref.name(), kind);
  if (!p) return field + ".name: no profile named '" + ref.name() + "'";
  if (p->kind != kind) {
    return field + ".name: '" + ref.name() + "' is a " + profile::KindName(p->kind) +
           " profile, not a " + profile::KindName(kind);
  }
  *out = *p;
  return std::nullopt;
}

std::vector<SpecProfile> SpecProfiles(const wheelwear::v1::JobSpec& spec) {
  using wheelwear::v1::ProfileRef;
  auto set = [](const ProfileRef& r) { return r.ref_case() != ProfileRef::REF_NOT_SET; };
  std::vector<SpecProfile> out = {
      {"wheel_profile", profile::ProfileKind::kWheel, &spec.wheel_profile()},
      {"rail_profile", profile::ProfileKind::kRail, &spec.rail_profile()}};
  const auto& own = spec.wheel_profiles();
  const std::pair<const char*, const ProfileRef*> wheels[] = {{"wheel_profiles.lf", &own.lf()},
                                                              {"wheel_profiles.rf", &own.rf()},
                                                              {"wheel_profiles.lr", &own.lr()},
                                                              {"wheel_profiles.rr", &own.rr()}};
  for (int w = 0; w < 4; ++w) {
    const auto& [field, ref] = wheels[w];
    if (set(*ref)) out.push_back({field, profile::ProfileKind::kWheel, ref, w});
  }
  if (set(spec.right_rail_profile())) {
    out.push_back(
        {"right_rail_profile", profile::ProfileKind::kRail, &spec.right_rail_profile(), -1, true});
  }
  return out;
}

std::vector<MutableSpecProfile> SpecProfiles(wheelwear::v1::JobSpec* spec) {
  std::vector<MutableSpecProfile> out = {
      {"wheel_profile", profile::ProfileKind::kWheel, spec->mutable_wheel_profile()},
      {"rail_profile", profile::ProfileKind::kRail, spec->mutable_rail_profile()}};
  const std::vector<SpecProfile> all = SpecProfiles(std::as_const(*spec));
  for (auto p = all.begin() + 2; p != all.end(); ++p) {
    // Set fields: the references are the mutable spec's own submessages, not default instances.
    out.push_back({p->field, p->kind, const_cast<wheelwear::v1::ProfileRef*>(p->ref), p->own_wheel,
                   p->right_rail});
  }
  return out;
}

std::optional<std::string> ResolveWheelsetProfiles(const wheelwear::v1::ProfileRef& left_wheel,
                                                   const wheelwear::v1::ProfileRef& right_wheel,
                                                   const wheelwear::v1::ProfileRef& left_rail,
                                                   const wheelwear::v1::ProfileRef& right_rail,
                                                   const ProfileLookup& lookup,
                                                   std::array<profile::Profile, 4>* out) {
  const wheelwear::v1::ProfileRef* refs[4] = {&left_wheel, &right_wheel, &left_rail, &right_rail};
  const char* fields[4] = {"left_wheel", "right_wheel", "left_rail", "right_rail"};
  for (size_t i = 0; i < 4; ++i) {
    const bool unset = refs[i]->ref_case() == wheelwear::v1::ProfileRef::REF_NOT_SET;
    const size_t from = i % 2 == 1 && unset ? i - 1 : i;
    const auto kind = i < 2 ? profile::ProfileKind::kWheel : profile::ProfileKind::kRail;
    if (auto e = ResolveProfile(*refs[from], kind, fields[from], lookup, &(*out)[i])) return e;
  }
  return std::nullopt;
}

std::optional<std::string> ToTrackSetup(const wheelwear::v1::TrackGeometry& g,
                                        const std::string& field, geometry::TrackSetup* track) {
  geometry::TrackSetup t = *track;
  if (g.has_rail_cant_rad()) t.rail_cant_rad = g.rail_cant_rad();
  t.rail_gauge_m = Or(g.rail_gauge_m(), t.rail_gauge_m);
  t.flange_back_distance_m = Or(g.wheelset_gauge_m(), t.flange_back_distance_m);
  t.gauge_depth_m = Or(g.gauge_depth_m(), t.gauge_depth_m);
  const double r0 = Or(g.nominal_rolling_radius_m(), t.left_nominal_radius_m);
  t.left_nominal_radius_m = t.right_nominal_radius_m = r0;
  if (!(std::abs(t.rail_cant_rad) < 0.2)) {
    return FieldError(field + ".rail_cant_rad", "must be within +/-0.2 rad", t.rail_cant_rad);
  }
  if (!(t.rail_gauge_m > 0.5 && t.rail_gauge_m < 2.0)) {
    return FieldError(field + ".rail_gauge_m", "must be in (0.5, 2) m", t.rail_gauge_m);
  }
  if (!(t.flange_back_distance_m > 0.4 && t.flange_back_distance_m < t.rail_gauge_m)) {
    return FieldError(field + ".wheelset_gauge_m", "must be positive and below the rail gauge",
                      t.flange_back_distance_m);
  }
  if (!(r0 > 0.2 && r0 < 1.0)) {
    return FieldError(field + ".nominal_rolling_radius_m", "must be in (0.2, 1) m", r0);
  }
  if (!(t.gauge_depth_m >= 0 && t.gauge_depth_m < 0.05)) {
    return FieldError(field + ".gauge_depth_m", "must be in [0, 0.05) m", t.gauge_depth_m);
  }

  *track = t;
  return std::nullopt;
}

wheelwear::v1::TrackGeometry EuropeanTrackGeometry() {
  const geometry::TrackSetup en = geometry::EuropeanTrackSetup();
  wheelwear::v1::TrackGeometry t;  // the cant left unset: 1:40, the default
  t.set_rail_gauge_m(en.rail_gauge_m);
  t.set_gauge_depth_m(en.gauge_depth_m);
  t.set_wheelset_gauge_m(en.flange_back_distance_m);
  t.set_nominal_rolling_radius_m(en.left_nominal_radius_m);
  return t;
}

ProfileLookup BuiltinProfiles() {
  return
      [](const std::string& name, profile::ProfileKind) { return profile::BuiltinProfile(name); };
}

ProfileLookup BuiltinsThen(ProfileFinder find) {
  return [find = std::move(find)](const std::string& name,
                                  profile::ProfileKind kind) -> std::optional<profile::Profile> {
    if (auto p = profile::BuiltinProfile(name)) return p;
    if (auto p = find(name, KindToProto(kind))) return ProfileFromProto(*p, kind);
    return std::nullopt;
  };
}

bool IsBuiltinProfile(const std::string& name) { return profile::BuiltinProfile(name).has_value(); }

std::optional<std::string> ParseCaseJson(const std::string& json, wheelwear::v1::JobSpec* spec) {
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  const auto status = google::protobuf::util::JsonStringToMessage(json, spec, options);
  if (!status.ok()) {
    // Protobuf adds an excerpt of the input on further lines; the first line says what is wrong.
    std::string message(status.message());
    message = message.substr(0, message.find('\n'));
    return "case file: " + message;
  }
  return std::nullopt;
}

namespace {

std::optional<std::string> ReadBeside(const std::string& case_dir, const std::string& name,
                                      const std::string& field, std::string* text) {
  const std::filesystem::path path = std::filesystem::path(case_dir) / name;
  if (!base::ReadFile(path.string(), text)) return field + ": cannot read " + path.string();
  return std::nullopt;
}

// A route file beside the case (`field`.file) read into the route's segments, the route's own
// settings (a friction, say) kept over the file's.
std::optional<std::string> InlineRouteFile(const std::string& case_dir, const std::string& field,
                                           wheelwear::v1::Route* own_route) {
  if (own_route->file().empty()) return std::nullopt;
  const std::string name = own_route->file();
  const std::filesystem::path path = std::filesystem::path(case_dir) / name;
  std::string text;
  if (auto e = ReadBeside(case_dir, name, field + ".file", &text)) return e;
  wheelwear::v1::Route route;
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  const auto status = google::protobuf::util::JsonStringToMessage(text, &route, options);
  if (!status.ok()) {
    std::string message(status.message());
    return field + ".file: " + path.string() + ": " + message.substr(0, message.find('\n'));
  }
  if (!route.file().empty()) {
    return field + ".file: " + path.string() + ": a route file names no file";
  }
  wheelwear::v1::Route merged = route;
  wheelwear::v1::Route own = *own_route;
  own.clear_file();
  if (own.segments_size() > 0) return field + ": give segments or a file, not both";
  merged.MergeFrom(own);
  if (merged.name().empty()) merged.set_name(name);
  *own_route = merged;
  return std::nullopt;
}

}  // namespace

std::optional<std::string> InlineCaseFiles(const std::string& case_dir,
                                           wheelwear::v1::JobSpec* spec) {
  if (spec->track().has_measured() && !spec->track().measured().file().empty()) {
    auto* m = spec->mutable_track()->mutable_measured();
    if (!m->csv().empty()) return std::string("track.measured: give csv or a file, not both");
    if (auto e = ReadBeside(case_dir, m->file(), "track.measured.file", m->mutable_csv())) return e;
    if (m->name().empty()) m->set_name(m->file());
    m->clear_file();
  }
  if (spec->has_route()) {
    if (auto e = InlineRouteFile(case_dir, "route", spec->mutable_route())) return e;
  }
  for (int i = 0; i < spec->life().operating_cases_size(); ++i) {
    auto* o = spec->mutable_life()->mutable_operating_cases(i);
    if (!o->has_route()) continue;
    const std::string field = "life.operating_cases[" + std::to_string(i) + "].route";
    if (auto e = InlineRouteFile(case_dir, field, o->mutable_route())) return e;
  }
  return std::nullopt;
}

namespace {

// The life section over the case it belongs to (its wheel family's limits by default).
std::optional<std::string> ToLife(const wheelwear::v1::JobSpec& spec, const ProfileLookup& lookup,
                                  simulation::Case* c) {
  const wheelwear::v1::LifeSpec& l = spec.life();
  if (c->dynamics_only) return FieldError("life", "needs wear (dynamics_only is set)", 1);
  if (c->wear.driving == wear::WearLawKind::kWork && c->wear.scale_factor > 0) {
    return FieldError("life",
                      "needs a physical wear law: wear.physical, or wear.driving_law ARCHARD or "
                      "USFD, not the thesis' scale factor",
                      c->wear.scale_factor);
  }
  simulation::LifeSettings s;
  s.target_distance_m = Or(l.target_distance_km(), s.target_distance_m / 1e3) * 1e3;
  s.wear_step_m = Or(l.wear_step_m(), s.wear_step_m);
  s.samples = static_cast<int>(std::min<std::uint32_t>(Or(l.samples(), 1u), 1000000));
  s.seed = l.seed();
  s.tolerance_m = l.tolerance_m();
  s.max_steps = static_cast<int>(std::min<std::uint32_t>(Or(l.max_steps(), 400u), 1000000));
  s.threads = static_cast<int>(std::min<std::uint32_t>(Or(l.threads(), 1u), 1000000));
  if (l.has_friction_spread()) s.friction_spread = l.friction_spread();
  if (l.has_wear_coefficient_log_sd()) s.wear_coefficient_log_sd = l.wear_coefficient_log_sd();
  const bool aar = profile::IsAarWheel(c->wheel);
  s.limits = aar ? simulation::AarLimits() : simulation::En15313Limits();
  const wheelwear::v1::WheelLimits& g = l.limits();
  if (g.has_sh_max_m()) s.limits.sh_max_m = g.sh_max_m();
  if (g.has_sd_min_m()) s.limits.sd_min_m = g.sd_min_m();
  if (g.has_qr_min_m()) s.limits.qr_min_m = g.qr_min_m();
  if (g.has_hollow_max_m()) s.limits.hollow_max_m = g.hollow_max_m();
  if (g.has_vertical_flange_max_m()) s.limits.vertical_flange_max_m = g.vertical_flange_max_m();
  // Each operating case is the life's case with its changes, converted as any case (its
  // defaults, the time step by its load, its route's speeds), its errors named under its place.
  for (int i = 0; i < l.operating_cases_size(); ++i) {
    const wheelwear::v1::OperatingCase& o = l.operating_cases(i);
    const std::string where = "life.operating_cases[" + std::to_string(i) + "]";
    wheelwear::v1::JobSpec variant = spec;
    variant.clear_life();
    if (o.has_load()) variant.set_load(o.load());
    if (o.has_speed_m_per_s()) variant.set_speed_m_per_s(o.speed_m_per_s());
    if (o.has_friction_coefficient()) variant.set_friction_coefficient(o.friction_coefficient());
    if (o.has_route()) *variant.mutable_route() = o.route();
    if (o.has_simulated_time_s()) {
      variant.set_simulated_time_s(o.simulated_time_s());
    } else if (o.has_route()) {
      variant.clear_simulated_time_s();  // its own route's time, not the case's
    }
    auto oc = std::make_shared<simulation::Case>();
    if (auto e = ToCase(variant, lookup, oc.get())) return where + "." + *e;
    s.operating_cases.push_back(
        {o.name().empty() ? std::to_string(i) : o.name(), o.share(), std::move(oc)});
  }
  if (auto e = simulation::ValidateLife(s)) return e;
  c->life = s;
  return std::nullopt;
}

}  // namespace

std::optional<std::string> ToFastsimCorrection(wheelwear::v1::CreepForceModel model,
                                               const std::string& field,
                                               contact::FastsimCorrection* out) {
  switch (model) {
    case wheelwear::v1::CREEP_FORCE_MODEL_UNSPECIFIED:
    case wheelwear::v1::CREEP_FORCE_MODEL_FASTSIM_EXACT:
      *out = contact::FastsimCorrection::kExact;
      return std::nullopt;
    case wheelwear::v1::CREEP_FORCE_MODEL_FASTSIM:
      *out = contact::FastsimCorrection::kNone;
      return std::nullopt;
    default:
      return FieldError(
          field, "must be CREEP_FORCE_MODEL_FASTSIM or CREEP_FORCE_MODEL_FASTSIM_EXACT", model);
  }
}

std::optional<std::string> ToCase(const wheelwear::v1::JobSpec& spec, const ProfileLookup& lookup,
                                  simulation::Case* out) {
  simulation::Case c;
  // Protobuf keeps numbers outside an enum (JSON "load": 7 parses); refuse them by name.
  if (!wheelwear::v1::VehicleLoad_IsValid(spec.load())) {
    return FieldError("load", "is not a known load (EMPTY or FULL)", spec.load());
  }
  const bool full = spec.load() == wheelwear::v1::VEHICLE_LOAD_FULL;
  c.vehicle.parameters = full ? vehicle::LoadedHopperCar() : vehicle::EmptyHopperCar();

  auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(spec.speed_m_per_s()) || !(spec.speed_m_per_s() >= constants::kMinRunSpeed_m_per_s) ||
      spec.speed_m_per_s() > constants::kMaxRunSpeed_m_per_s) {
    return FieldError("speed_m_per_s", "must be in [1, 100] m/s", spec.speed_m_per_s());
  }
  c.vehicle.speed_m_per_s = spec.speed_m_per_s();
  const double mu = Or(spec.friction_coefficient(), 0.5);
  if (!finite(mu) || !(mu > 0) || mu > 1.5) {
    return FieldError("friction_coefficient", "must be in (0, 1.5]", spec.friction_coefficient());
  }
  c.vehicle.friction_coefficient = mu;

  double route_time_s = 0;
  if (spec.has_route()) {
    if (auto e = ToRouteSpec(spec.route(), c.vehicle.speed_m_per_s, mu, &c.route)) return e;
    route_time_s = track::Route(c.route).run_time_s();
  }
  // With a route, the time it takes by default, and at most that.
  const double t_end = Or(spec.simulated_time_s(), spec.has_route() ? route_time_s : 10.0);
  if (!finite(t_end) || !(t_end > 0) || t_end > 3600) {
    return FieldError(
        spec.has_route() && spec.simulated_time_s() == 0 ? "route" : "simulated_time_s",
        "must take (0, 3600] s to run", t_end);
  }
  if (spec.has_route() && t_end > route_time_s * (1 + 1e-9)) {
    return FieldError("simulated_time_s", "must be at most the route's running time", t_end);
  }
  // The thesis' steps: 1e-3 s empty, 4e-4 s loaded.
  const double dt = Or(spec.time_step_s(), full ? 4e-4 : 1e-3);
  if (!finite(dt) || !(dt >= 1e-5) || dt > 5e-3) {
    return FieldError("time_step_s", "must be in [1e-5, 5e-3] s", spec.time_step_s());
  }
  if (t_end / dt > 5e7) return FieldError("time_step_s", "gives more than 5e7 steps", dt);
  const double hist = Or(spec.history_interval_s(), 0.01);
  if (!finite(hist) || hist < dt || hist > t_end) {
    return FieldError("history_interval_s", "must be between time_step_s and simulated_time_s",
                      spec.history_interval_s());
  }
  c.dynamics.time_step_s = dt;
  c.dynamics.simulated_time_s = t_end;
  c.dynamics.history_interval_s = hist;

  if (spec.fastsim_grid_nx() > 100) {
    return FieldError("fastsim_grid_nx", "must be at most 100", spec.fastsim_grid_nx());
  }
  if (spec.fastsim_grid_ny() > 100) {
    return FieldError("fastsim_grid_ny", "must be at most 100", spec.fastsim_grid_ny());
  }
  if (spec.contact_patches_per_wheel() > static_cast<unsigned>(geometry::kMaxPatches)) {
    return FieldError("contact_patches_per_wheel", "must be at most 3 (0: every patch)",
                      spec.contact_patches_per_wheel());
  }
  if (spec.contact_patches_per_wheel() > 0) {
    c.vehicle.max_patches_per_wheel = static_cast<int>(spec.contact_patches_per_wheel());
  }
  if (auto e = ToFastsimCorrection(spec.creep_force_model(), "creep_force_model",
                                   &c.vehicle.fastsim_correction)) {
    return e;
  }
  if (!wheelwear::v1::ContactModel_IsValid(spec.contact_model())) {
    return FieldError("contact_model",
                      "must be CONTACT_MODEL_HERTZ or CONTACT_MODEL_KIK_PIOTROWSKI",
                      spec.contact_model());
  }
  if (spec.contact_model() == wheelwear::v1::CONTACT_MODEL_KIK_PIOTROWSKI) {
    // The tables carry each patch at the static wheel load, which the dynamics scale.
    c.vehicle.non_hertz = true;
    c.geometry.non_hertz_reference_load_n = 0.5 * vehicle::WheelsetLoadN(c.vehicle.parameters);
    c.geometry.non_hertz_youngs_modulus_pa = c.vehicle.material.youngs_modulus_pa;
    c.geometry.non_hertz_poisson_ratio = c.vehicle.material.poisson_ratio;
  }
  // The forces' grid, unset: the thesis' 10 x 10; Hertzian patches corrected to the exact theory
  // need only 6 x 6, which the correction makes as close to it as 10 x 10 (on the 104 held-out
  // cases worst 0.023 and mean 0.0046 mu N, against 0.024 and 0.0037; docs/model.md). The strips of
  // non-Hertzian patches are not corrected and keep 10.
  const int unset =
      c.vehicle.fastsim_correction == contact::FastsimCorrection::kExact && !c.vehicle.non_hertz
          ? kCorrectedForcesGrid
          : 10;
  const int nx = static_cast<int>(spec.fastsim_grid_nx());
  const int ny = static_cast<int>(spec.fastsim_grid_ny());
  c.vehicle.fastsim_nx = nx > 0 ? nx : unset;
  c.vehicle.fastsim_ny = ny > 0 ? ny : unset;

  const auto& tr = spec.track();
  const int cls = tr.fra_class() == 0 ? 5 : static_cast<int>(tr.fra_class());
  if (cls < 4 || cls > 6) return FieldError("track.fra_class", "must be 4, 5 or 6", tr.fra_class());
  c.alignment.fra_class = cls;
  const double mult = tr.has_amplitude_multiplier() ? tr.amplitude_multiplier() : 1.0;
  if (!finite(mult) || mult < 0 || mult > 20) {
    return FieldError("track.amplitude_multiplier", "must be in [0, 20]", mult);
  }
  c.alignment.amplitude_multiplier = mult;
  switch (tr.alignment_scale()) {
    case v1::ALIGNMENT_SCALE_UNSPECIFIED:
    case v1::ALIGNMENT_SCALE_AS_PRINTED:
      c.alignment.scale = track::AlignmentScale::kAsPrinted;
      break;
    case v1::ALIGNMENT_SCALE_THESIS_RUNS:
      c.alignment.scale = track::AlignmentScale::kThesisRuns;
      break;
    default:
      return FieldError("track.alignment_scale", "is not a known scale", tr.alignment_scale());
  }
  c.alignment.seed = tr.seed();
  c.alignment.min_wavelength_m = Or(tr.min_wavelength_m(), 2.0);
  c.alignment.max_wavelength_m = Or(tr.max_wavelength_m(), 100.0);
  if (!(c.alignment.min_wavelength_m >= 0.5 && c.alignment.min_wavelength_m < 10000)) {
    return FieldError("track.min_wavelength_m", "must be in [0.5 m, 10 km)",
                      c.alignment.min_wavelength_m);
  }
  if (!(c.alignment.max_wavelength_m > c.alignment.min_wavelength_m &&
        c.alignment.max_wavelength_m <= 10000)) {
    return FieldError("track.max_wavelength_m",
                      "must be above track.min_wavelength_m and at most 10 km",
                      c.alignment.max_wavelength_m);
  }

  if (tr.has_measured()) {
    const auto& m = tr.measured();
    if (!m.file().empty()) {
      return "track.measured.file: '" + m.file() +
             "' is a file the daemon cannot read: the CLI sends its text (wheelwear run and "
             "submit read it beside the case)";
    }
    if (auto e = track::ParseMeasuredTrackCsv(m.csv(), &c.measured)) {
      return "track.measured" + (m.name().empty() ? std::string() : " (" + m.name() + ")") + ": " +
             *e;
    }
    // It must cover the run: both wheelsets, to its end.
    const double end_m = track::Route(c.route.segments.empty()
                                          ? track::TangentRoute(1.0, c.vehicle.speed_m_per_s, mu)
                                          : c.route)
                             .MotionAt(c.dynamics.simulated_time_s)
                             .distance_m +
                         c.vehicle.parameters.half_wheelbase_m;
    if (c.measured.distance_m.back() < end_m) {
      return FieldError(
          "track.measured",
          "ends before the run does, at " + std::to_string(static_cast<long>(end_m)) + " m",
          c.measured.distance_m.back());
    }
  }
  if (auto e = ToTrackSetup(spec.track_geometry(), "track_geometry", &c.track)) return e;
  // A measured gauge within the FRA track safety standards' limits for any class (49 CFR
  // 213.53: at least 4 ft 8 in, at most 4 ft 10 in), taken about the case's gauge.
  for (size_t i = 0; i < c.measured.gauge_m.size(); ++i) {
    const double d = c.measured.gauge_m[i] - c.track.rail_gauge_m;
    if (d < -0.0127 || d > 0.0381) {
      std::ostringstream why;
      why.precision(6);
      why << "the gauge at " << c.measured.distance_m[i] << " m is " << std::abs(d) * 1e3 << " mm "
          << (d < 0 ? "tight" : "wide") << " of track_geometry.rail_gauge_m "
          << c.track.rail_gauge_m << " m; at most 12.7 mm tight or 38.1 mm wide (49 CFR 213.53)";
      return FieldError("track.measured", why.str(), c.measured.gauge_m[i]);
    }
  }

  for (const SpecProfile& p : SpecProfiles(spec)) {
    profile::Profile* target = p.own_wheel >= 0                         ? &c.own_wheels[p.own_wheel]
                               : p.right_rail                           ? &c.right_rail
                               : p.kind == profile::ProfileKind::kWheel ? &c.wheel
                                                                        : &c.rail;
    if (auto e = ResolveProfile(*p.ref, p.kind, p.field, lookup, target)) return e;
  }
  const auto& radii = spec.wheel_radii_m();
  const std::pair<const char*, double> own_radii[4] = {
      {"lf", radii.lf()}, {"rf", radii.rf()}, {"lr", radii.lr()}, {"rr", radii.rr()}};
  for (int w = 0; w < 4; ++w) {
    const double r = own_radii[w].second;
    if (r == 0) continue;
    if (!(r > 0.2 && r < 1.0)) {
      return FieldError(std::string("wheel_radii_m.") + own_radii[w].first,
                        "must be in (0.2, 1) m, or 0 for track_geometry.nominal_rolling_radius_m",
                        r);
    }
    c.own_radii_m[w] = r;
  }
  // Every wheel is gauged as its family (the case's wheel's) is, from its own back face.
  for (int w = 0; w < 4; ++w) {
    c.measures[w] =
        profile::GaugeSettings(simulation::NewWheel(c, w), profile::IsAarWheel(c.wheel));
  }
  c.dynamics_only = spec.dynamics_only();
  if (spec.has_geometry_refresh_interval_s()) {
    const double refresh = spec.geometry_refresh_interval_s();
    if (!finite(refresh) || refresh < 0 || refresh > t_end) {
      return FieldError("geometry_refresh_interval_s", "must be between 0 and simulated_time_s",
                        refresh);
    }
    c.geometry_refresh_interval_s = refresh;
  }
  const auto& wear = spec.wear();
  if (wear.has_physical()) {
    const auto& ph = wear.physical();
    const double k = Or(ph.wear_index_m2_per_n(), 1.74e-13);
    if (!finite(k) || !(k > 0) || k > 1e-9) {
      return FieldError("wear.physical.wear_index_m2_per_n", "must be in (0, 1e-9] m^2/N", k);
    }
    const double amp = Or(ph.distance_amplification(), 1.0);
    if (!finite(amp) || !(amp > 0) || amp > 1e9) {
      return FieldError("wear.physical.distance_amplification", "must be in (0, 1e9]", amp);
    }
    c.wear.wear_index_m2_per_n = k;
    c.wear.distance_amplification = amp;
    c.wear.scale_factor = 0;
  } else {
    // The thesis' mode by default, with its scale factor of most cases.
    const double sc = wear.has_scale_factor() ? wear.scale_factor() : 0.03;
    if (!finite(sc) || !(sc > 0) || sc > 100) {
      return FieldError("wear.scale_factor", "must be in (0, 100]", sc);
    }
    c.wear.scale_factor = sc;
  }
  const double threshold = Or(wear.update_threshold_m3(), c.wear.update_threshold_m3);
  if (!finite(threshold) || !(threshold >= 1e-10) || threshold > 1e-4) {
    return FieldError("wear.update_threshold_m3", "must be in [1e-10, 1e-4] m^3", threshold);
  }
  c.wear.update_threshold_m3 = threshold;
  if (!wheelwear::v1::WearLaw_IsValid(wear.driving_law())) {
    return FieldError("wear.driving_law", "is not a known law (WORK, ARCHARD or USFD)",
                      wear.driving_law());
  }
  c.wear.driving = wear.driving_law() == wheelwear::v1::WEAR_LAW_ARCHARD
                       ? wear::WearLawKind::kArchard
                   : wear.driving_law() == wheelwear::v1::WEAR_LAW_USFD ? wear::WearLawKind::kUsfd
                                                                        : wear::WearLawKind::kWork;
  const double hardness = Or(wear.archard_hardness_pa(), c.wear.archard.hardness_pa);
  if (!finite(hardness) || hardness < 5e8 || hardness > 1e10) {
    return FieldError("wear.archard_hardness_pa", "must be between 5e8 and 1e10 Pa", hardness);
  }
  c.wear.archard.hardness_pa = hardness;
  if (spec.has_life()) {
    if (auto e = ToLife(spec, lookup, &c)) return e;
  }
  *out = std::move(c);
  return std::nullopt;
}

profile::Profile ProfileFromProto(const wheelwear::v1::Profile& in, profile::ProfileKind kind) {
  profile::Profile p;
  p.name = in.name();
  p.kind = kind;
  p.y_m.assign(in.y_m().begin(), in.y_m().end());
  p.z_m.assign(in.z_m().begin(), in.z_m().end());
  p.source = in.source();
  return p;
}

profile::WheelMeasures MeasuresFromProto(const wheelwear::v1::WheelMeasures& m) {
  return {m.flange_height_m(), m.flange_thickness_m(), m.flange_slope_m(), m.hollow_m(),
          m.vertical_flange_m()};
}

void MeasuresToProto(const profile::WheelMeasures& from, wheelwear::v1::WheelMeasures* to) {
  to->set_flange_height_m(from.flange_height_m);
  to->set_flange_thickness_m(from.flange_thickness_m);
  to->set_flange_slope_m(from.flange_slope_m);
  to->set_hollow_m(from.hollow_m);
  to->set_vertical_flange_m(from.vertical_flange_m);
}

profile::ProfileKind KindFromProto(wheelwear::v1::ProfileKind kind) {
  return kind == wheelwear::v1::PROFILE_KIND_RAIL ? profile::ProfileKind::kRail
                                                  : profile::ProfileKind::kWheel;
}

wheelwear::v1::ProfileKind KindToProto(profile::ProfileKind kind) {
  return kind == profile::ProfileKind::kRail ? wheelwear::v1::PROFILE_KIND_RAIL
                                             : wheelwear::v1::PROFILE_KIND_WHEEL;
}

wheelwear::v1::Profile ProfileToProto(const profile::Profile& p) {
  wheelwear::v1::Profile out;
  out.set_name(p.name);
  out.set_kind(KindToProto(p.kind));
  for (double y : p.y_m) out.add_y_m(y);
  for (double z : p.z_m) out.add_z_m(z);
  out.set_source(p.source);
  return out;
}

wheelwear::v1::Result ToResult(const simulation::CaseResult& r, bool wear) {
  wheelwear::v1::Result out;
  out.set_status(simulation::OutcomeName(r.outcome));
  out.set_reason(r.reason);
  const auto& s = r.summary;
  out.set_simulated_time_s(s.simulated_time_s);
  out.set_distance_m(s.distance_m);
  out.set_steps(static_cast<std::uint64_t>(s.steps));
  out.set_max_abs_lateral_front_m(s.max_abs_lateral_front_m);
  out.set_max_abs_lateral_rear_m(s.max_abs_lateral_rear_m);
  out.set_flange_contact_time_fraction_front(s.flange_contact_time_fraction_front);
  out.set_flange_contact_time_fraction_rear(s.flange_contact_time_fraction_rear);
  out.set_dropped_patch_steps(static_cast<std::uint64_t>(s.dropped_patch_steps));
  out.set_beyond_validity_steps(static_cast<std::uint64_t>(s.beyond_validity_steps));
  for (const simulation::SegmentResult& g : r.segments) {
    auto* x = out.add_segments();
    x->set_start_m(g.start_m);
    x->set_end_m(g.end_m);
    x->set_radius_m(g.radius_m);
    x->set_direction(g.direction == track::CurveDirection::kLeft
                         ? wheelwear::v1::CURVE_DIRECTION_LEFT
                     : g.direction == track::CurveDirection::kRight
                         ? wheelwear::v1::CURVE_DIRECTION_RIGHT
                         : wheelwear::v1::CURVE_DIRECTION_UNSPECIFIED);
    x->set_time_s(g.time_s);
    for (auto [to, from] :
         {std::pair{x->mutable_flange_contact_time_fraction(), g.flange_contact_time_fraction},
          std::pair{x->mutable_volume_m3(), g.volume_m3}}) {
      to->set_lf(from[0]);
      to->set_rf(from[1]);
      to->set_lr(from[2]);
      to->set_rr(from[3]);
    }
    x->set_mean_angle_of_attack_front_rad(g.mean_angle_of_attack_rad[0]);
    x->set_mean_angle_of_attack_rear_rad(g.mean_angle_of_attack_rad[1]);
    x->set_max_abs_angle_of_attack_front_rad(g.max_abs_angle_of_attack_rad[0]);
    x->set_max_abs_angle_of_attack_rear_rad(g.max_abs_angle_of_attack_rad[1]);
  }
  if (!wear) return out;
  for (int w = 0; w < 4; ++w) {
    auto* x = out.add_wheels();
    const auto& y = r.wheels[w];
    x->set_wheel(static_cast<wheelwear::v1::Wheel>(w + 1));
    x->set_relative_wear_rate(y.relative_wear_rate);
    x->set_wear_rate_m3_per_m(y.wear_rate_m3_per_m);
    x->set_wear_rate_m3_per_s(y.wear_rate_m3_per_s);
    x->set_wear_rate_m3_per_m_sliding(y.wear_rate_m3_per_m_sliding);
    x->set_profile_changes(static_cast<std::uint32_t>(y.profile_changes));
    x->set_volume_m3(y.volume_m3);
    x->set_work_j(y.work_j);
    x->set_sliding_distance_m(y.sliding_distance_m);
    if (y.measures) MeasuresToProto(*y.measures, x->mutable_measures());
    if (y.new_measures) MeasuresToProto(*y.new_measures, x->mutable_new_measures());
    for (int k = 0; k < wear::kWearLawCount; ++k) {
      const simulation::LawWear& lw = y.laws[k];
      auto* l = x->add_laws();
      l->set_law(static_cast<wheelwear::v1::WearLaw>(k + 1));
      l->set_volume_m3(lw.volume_m3);
      l->set_volume_mm3_per_km(lw.volume_mm3_per_km);
      l->set_max_depth_mm_per_10000km(lw.max_depth_mm_per_10000km);
    }
  }
  return out;
}

std::vector<wheelwear::v1::WearDepth> ToWearDepth(const simulation::CaseResult& r,
                                                  size_t max_values) {
  std::vector<wheelwear::v1::WearDepth> out;
  const size_t per_element = 1 + wear::kWearLawCount;
  const size_t elements = std::max<size_t>(1, max_values / per_element);
  for (int w = 0; w < 4; ++w) {
    const simulation::WheelResult& x = r.wheels[w];
    for (size_t first = 0; first < x.wear_grid_y_m.size(); first += elements) {
      const size_t end = std::min(x.wear_grid_y_m.size(), first + elements);
      wheelwear::v1::WearDepth& d = out.emplace_back();
      d.set_wheel(static_cast<wheelwear::v1::Wheel>(w + 1));
      d.set_first_element(static_cast<std::uint32_t>(first));
      d.mutable_y_m()->Add(x.wear_grid_y_m.begin() + static_cast<std::ptrdiff_t>(first),
                           x.wear_grid_y_m.begin() + static_cast<std::ptrdiff_t>(end));
      for (int k = 0; k < wear::kWearLawCount; ++k) {
        const std::vector<double>& depth = x.laws[k].depth_mm_per_10000km;
        auto* l = d.add_laws();
        l->set_law(static_cast<wheelwear::v1::WearLaw>(k + 1));
        // A law without depths (none accumulated) reads as zero along the grid.
        for (size_t i = first; i < end; ++i) {
          l->add_depth_mm_per_10000km(i < depth.size() ? depth[i] : 0.0);
        }
      }
    }
  }
  return out;
}

std::optional<std::string> AddWearDepth(const wheelwear::v1::WearDepth& d,
                                        std::vector<wheelwear::v1::WearDepth>* depths) {
  if (d.wheel() < wheelwear::v1::WHEEL_LF || d.wheel() > wheelwear::v1::WHEEL_RR) {
    return "wheel: must be LF, RF, LR or RR (got " + std::to_string(d.wheel()) + ")";
  }
  size_t before = 0;
  for (const auto& x : *depths) {
    if (x.wheel() == d.wheel()) before += static_cast<size_t>(x.y_m_size());
  }
  if (d.first_element() != before) {
    return "first_element: " + std::to_string(d.first_element()) + " does not follow the " +
           std::to_string(before) + " elements before it";
  }
  if (d.laws_size() != wear::kWearLawCount) {
    return "laws: " + std::to_string(d.laws_size()) + " given, " +
           std::to_string(wear::kWearLawCount) + " expected";
  }
  for (int k = 0; k < wear::kWearLawCount; ++k) {
    const auto& l = d.laws(k);
    if (l.law() != static_cast<wheelwear::v1::WearLaw>(k + 1)) {
      return "laws[" + std::to_string(k) + "].law: out of order";
    }
    if (l.depth_mm_per_10000km_size() != d.y_m_size()) {
      return "laws[" + std::to_string(k) +
             "].depth_mm_per_10000km: " + std::to_string(l.depth_mm_per_10000km_size()) +
             " values for " + std::to_string(d.y_m_size()) + " elements";
    }
  }
  depths->push_back(d);
  return std::nullopt;
}

wheelwear::v1::LifeResult ToLifeResult(const simulation::LifeResult& r) {
  wheelwear::v1::LifeResult out;
  out.set_samples(static_cast<std::uint32_t>(r.samples.size()));
  std::uint32_t runs = 0;
  for (const simulation::LifeSample& s : r.samples) runs += static_cast<std::uint32_t>(s.runs);
  out.set_runs(runs);
  if (r.samples.empty()) return out;
  const simulation::LifeSample& nominal = r.samples[0];
  for (const simulation::LifeStep& step : nominal.steps) *out.add_steps() = ToLifeStep(step);
  for (int w = 0; w < 4; ++w) {
    auto* k = out.add_km_to_limit();
    k->set_wheel(static_cast<wheelwear::v1::Wheel>(w + 1));
    k->set_reached(nominal.wheels[w].reached);
    const simulation::Percentiles& p = r.km_to_limit[w];
    if (p.p10_m) k->set_p10(*p.p10_m / 1e3);
    if (p.p50_m) k->set_p50(*p.p50_m / 1e3);
    if (p.p90_m) k->set_p90(*p.p90_m / 1e3);
    k->set_governing(p.governing);
    k->set_error_km(nominal.wheels[w].error_m / 1e3);
  }
  return out;
}

wheelwear::v1::Result ToResult(const simulation::LifeResult& r) {
  wheelwear::v1::Result out;
  out.set_status(simulation::OutcomeName(r.outcome));
  out.set_reason(r.reason);
  *out.mutable_life() = ToLifeResult(r);
  return out;
}

wheelwear::v1::LifeStep ToLifeStep(const simulation::LifeStep& step) {
  wheelwear::v1::LifeStep x;
  x.set_distance_km(step.distance_m / 1e3);
  x.set_wear_step_m(step.wear_step_m);
  x.set_error_estimate_m(step.error_estimate_m);
  for (int w = 0; w < 4; ++w) {
    auto* lw = x.add_wheels();
    lw->set_wheel(static_cast<wheelwear::v1::Wheel>(w + 1));
    if (step.wheels[w].measures) MeasuresToProto(*step.wheels[w].measures, lw->mutable_measures());
    lw->set_volume_m3(step.wheels[w].volume_m3);
    if (step.wheels[w].p10) MeasuresToProto(*step.wheels[w].p10, lw->mutable_p10_measures());
    if (step.wheels[w].p90) MeasuresToProto(*step.wheels[w].p90, lw->mutable_p90_measures());
    for (const double v : step.wheels[w].volume_mm3_per_km) lw->add_volume_mm3_per_km(v);
  }
  return x;
}

simulation::LifeStep LifeStepFromProto(const wheelwear::v1::LifeStep& x) {
  simulation::LifeStep step;
  step.distance_m = x.distance_km() * 1e3;
  step.wear_step_m = x.wear_step_m();
  step.error_estimate_m = x.error_estimate_m();
  for (const auto& lw : x.wheels()) {
    const int w = static_cast<int>(lw.wheel()) - 1;
    if (w < 0 || w > 3) continue;
    if (lw.has_measures()) step.wheels[w].measures = MeasuresFromProto(lw.measures());
    if (lw.has_p10_measures()) step.wheels[w].p10 = MeasuresFromProto(lw.p10_measures());
    if (lw.has_p90_measures()) step.wheels[w].p90 = MeasuresFromProto(lw.p90_measures());
    step.wheels[w].volume_m3 = lw.volume_m3();
    for (int k = 0; k < lw.volume_mm3_per_km_size() && k < wear::kWearLawCount; ++k) {
      step.wheels[w].volume_mm3_per_km[k] = lw.volume_mm3_per_km(k);
    }
  }
  return step;
}

}  // namespace wheelwear::api
