#include "client/summary.h"

#include <tuple>

#include "api/contact.h"
#include "sim/vehicle/half_car.h"

namespace wheelwear::client {
namespace {

std::string_view LawName(wheelwear::v1::WearLaw law) {
  return wear::WearLawName(law == wheelwear::v1::WEAR_LAW_ARCHARD ? wear::WearLawKind::kArchard
                           : law == wheelwear::v1::WEAR_LAW_USFD  ? wear::WearLawKind::kUsfd
                                                                  : wear::WearLawKind::kWork);
}

nlohmann::json MeasuresJson(const wheelwear::v1::WheelMeasures& m) {
  return {{"sh_m", m.flange_height_m()},
          {"sd_m", m.flange_thickness_m()},
          {"qr_m", m.flange_slope_m()},
          {"hollow_m", m.hollow_m()},
          {"vertical_flange_m", m.vertical_flange_m()}};
}

nlohmann::json Optional(bool has, double v) { return has ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

nlohmann::json LifeJson(const wheelwear::v1::LifeResult& life) {
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& s : life.steps()) {
    nlohmann::json wheels = nlohmann::json::object();
    for (const auto& w : s.wheels()) {
      nlohmann::json x = w.has_measures() ? MeasuresJson(w.measures()) : nlohmann::json::object();
      x["volume_m3"] = w.volume_m3();
      if (w.has_p10_measures()) x["p10"] = MeasuresJson(w.p10_measures());
      if (w.has_p90_measures()) x["p90"] = MeasuresJson(w.p90_measures());
      wheels[vehicle::WheelName(static_cast<int>(w.wheel()) - 1)] = x;
    }
    steps.push_back({{"distance_km", s.distance_km()},
                     {"wear_step_m", s.wear_step_m()},
                     {"error_estimate_m", s.error_estimate_m()},
                     {"wheels", wheels}});
  }
  nlohmann::json km = nlohmann::json::object();
  for (const auto& k : life.km_to_limit()) {
    km[vehicle::WheelName(static_cast<int>(k.wheel()) - 1)] = {
        {"p10", Optional(k.has_p10(), k.p10())},
        {"p50", Optional(k.has_p50(), k.p50())},
        {"p90", Optional(k.has_p90(), k.p90())},
        {"governing", k.governing()},
        {"reached", k.reached()},
        {"error_km", k.error_km()}};
  }
  return {
      {"steps", steps}, {"km_to_limit", km}, {"samples", life.samples()}, {"runs", life.runs()}};
}

nlohmann::json SummaryJson(const wheelwear::v1::Result& r, const simulation::Case& c,
                           const wheelwear::v1::JobSpec& spec) {
  nlohmann::json summary = {
      {"status", r.status()},
      {"reason", r.reason()},
      {"simulated_time_s", r.simulated_time_s()},
      {"distance_m", r.distance_m()},
      {"steps", r.steps()},
      {"case",
       {{"wheel_profile", c.wheel.name},
        {"rail_profile", c.rail.name},
        {"speed_m_per_s", c.vehicle.speed_m_per_s},
        {"load", spec.load() == wheelwear::v1::VEHICLE_LOAD_FULL ? "full" : "empty"},
        {"fra_class", c.alignment.fra_class},
        {"amplitude_multiplier", c.alignment.amplitude_multiplier},
        {"alignment_scale",
         c.alignment.scale == track::AlignmentScale::kThesisRuns ? "thesis-runs" : "as-printed"},
        {"seed", c.alignment.seed},
        {"time_step_s", c.dynamics.time_step_s},
        {"geometry_refresh_interval_s", c.geometry_refresh_interval_s},
        {"contact_patches_per_wheel", c.vehicle.max_patches_per_wheel},
        {"contact_model", c.vehicle.non_hertz ? "kik-piotrowski" : "hertz"},
        {"creep_force_model", api::CreepForceModelName(spec.creep_force_model())}}},
      {"dynamics",
       {{"max_abs_lateral_m",
         {{"front", r.max_abs_lateral_front_m()}, {"rear", r.max_abs_lateral_rear_m()}}},
        {"flange_contact_time_fraction",
         {{"front", r.flange_contact_time_fraction_front()},
          {"rear", r.flange_contact_time_fraction_rear()}}},
        {"dropped_patch_steps", r.dropped_patch_steps()},
        {"beyond_validity_steps", r.beyond_validity_steps()}}}};
  // Each wheel's and rail's own profile, where the case gives them (wheel_profiles,
  // right_rail_profile); otherwise the names above.
  nlohmann::json& k = summary["case"];
  for (int w = 0; w < 4; ++w) {
    k["wheel_profiles"][vehicle::WheelName(w)] = simulation::NewWheel(c, w).name;
  }
  k["rail_profiles"] = {{"left", simulation::RailOf(c, true).name},
                        {"right", simulation::RailOf(c, false).name}};
  for (int w = 0; w < 4; ++w) {
    k["wheel_radii_m"][vehicle::WheelName(w)] = simulation::NominalRadiusM(c, w);
  }
  // A life's operating cases, their shares as fractions of the mileage.
  if (c.life && !c.life->operating_cases.empty()) {
    const std::vector<double> share = simulation::ShareFractions(c.life->operating_cases);
    nlohmann::json cases = nlohmann::json::array();
    for (size_t i = 0; i < c.life->operating_cases.size(); ++i) {
      const simulation::OperatingCase& o = c.life->operating_cases[i];
      const auto& given = spec.life().operating_cases(static_cast<int>(i));
      const auto load = given.has_load() ? given.load() : spec.load();
      cases.push_back({{"name", o.name},
                       {"share", share[i]},
                       {"load", load == wheelwear::v1::VEHICLE_LOAD_FULL ? "full" : "empty"},
                       {"speed_m_per_s", o.c->vehicle.speed_m_per_s},
                       {"friction_coefficient", o.c->vehicle.friction_coefficient},
                       {"time_step_s", o.c->dynamics.time_step_s}});
    }
    k["operating_cases"] = cases;
  }
  if (r.segments_size() > 0) {
    nlohmann::json segments = nlohmann::json::array();
    auto wheels = [](const wheelwear::v1::WheelValues& v) {
      return nlohmann::json{{"LF", v.lf()}, {"RF", v.rf()}, {"LR", v.lr()}, {"RR", v.rr()}};
    };
    for (const auto& g : r.segments()) {
      const char* direction = g.direction() == wheelwear::v1::CURVE_DIRECTION_LEFT    ? "left"
                              : g.direction() == wheelwear::v1::CURVE_DIRECTION_RIGHT ? "right"
                                                                                      : "tangent";
      segments.push_back(
          {{"start_m", g.start_m()},
           {"end_m", g.end_m()},
           {"radius_m", g.radius_m()},
           {"direction", direction},
           {"time_s", g.time_s()},
           {"flange_contact_time_fraction", wheels(g.flange_contact_time_fraction())},
           {"volume_m3", wheels(g.volume_m3())},
           {"mean_angle_of_attack_rad",
            {{"front", g.mean_angle_of_attack_front_rad()},
             {"rear", g.mean_angle_of_attack_rear_rad()}}},
           {"max_abs_angle_of_attack_rad",
            {{"front", g.max_abs_angle_of_attack_front_rad()},
             {"rear", g.max_abs_angle_of_attack_rear_rad()}}}});
    }
    summary["segments"] = segments;
    summary["case"]["route"] = spec.route().name();
  }
  if (r.has_life()) summary["life"] = LifeJson(r.life());
  if (c.dynamics_only) return summary;
  nlohmann::json wheels = nlohmann::json::object();
  for (const auto& x : r.wheels()) {
    wheels[vehicle::WheelName(static_cast<int>(x.wheel()) - 1)] = {
        {"relative_wear_rate", x.relative_wear_rate()},
        {"wear_rate_m3_per_m", x.wear_rate_m3_per_m()},
        {"wear_rate_m3_per_s", x.wear_rate_m3_per_s()},
        {"wear_rate_m3_per_m_sliding", x.wear_rate_m3_per_m_sliding()},
        {"profile_changes", x.profile_changes()},
        {"volume_m3", x.volume_m3()},
        {"work_j", x.work_j()},
        {"sliding_distance_m", x.sliding_distance_m()}};
    auto& wheel = wheels[vehicle::WheelName(static_cast<int>(x.wheel()) - 1)];
    for (const auto& l : x.laws()) {
      wheel["laws"][std::string(LawName(l.law()))] = {
          {"volume_m3", l.volume_m3()},
          {"volume_mm3_per_km", l.volume_mm3_per_km()},
          {"max_depth_mm_per_10000km", l.max_depth_mm_per_10000km()}};
    }
    for (auto [key, m, has] :
         {std::tuple{"measures", &x.measures(), x.has_measures()},
          std::tuple{"new_measures", &x.new_measures(), x.has_new_measures()}}) {
      if (has) wheel[key] = MeasuresJson(*m);
    }
  }
  summary["wheels"] = wheels;
  summary["wear"] = {
      {"driving_law", std::string(wear::WearLawName(c.wear.driving))},
      {"scale_factor", c.wear.scale_factor},
      {"wear_index_m2_per_n", c.wear.scale_factor > 0 ? 0.0 : c.wear.wear_index_m2_per_n},
      {"update_threshold_m3", c.wear.update_threshold_m3}};
  return summary;
}

}  // namespace wheelwear::client
