#include "client/summary.h"

#include <tuple>

#include "api/contact.h"
#include "wheelwear/v1/names.h"

namespace wheelwear::client {
namespace {

const char* WheelName(int w) {
  return wheelwear::v1::WheelName(static_cast<wheelwear::v1::Wheel>(w + 1));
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
      wheels[WheelName(static_cast<int>(w.wheel()) - 1)] = x;
    }
    steps.push_back({{"distance_km", s.distance_km()},
                     {"wear_step_m", s.wear_step_m()},
                     {"error_estimate_m", s.error_estimate_m()},
                     {"wheels", wheels}});
  }
  nlohmann::json km = nlohmann::json::object();
  for (const auto& k : life.km_to_limit()) {
    km[WheelName(static_cast<int>(k.wheel()) - 1)] = {{"p10", Optional(k.has_p10(), k.p10())},
                                                      {"p50", Optional(k.has_p50(), k.p50())},
                                                      {"p90", Optional(k.has_p90(), k.p90())},
                                                      {"governing", k.governing()},
                                                      {"reached", k.reached()},
                                                      {"error_km", k.error_km()}};
  }
  return {
      {"steps", steps}, {"km_to_limit", km}, {"samples", life.samples()}, {"runs", life.runs()}};
}

nlohmann::json SummaryJson(const wheelwear::v1::Result& r, const api::CaseFacts& c,
                           const wheelwear::v1::JobSpec& spec) {
  nlohmann::json summary = {
      {"status", r.status()},
      {"reason", r.reason()},
      {"simulated_time_s", r.simulated_time_s()},
      {"distance_m", r.distance_m()},
      {"steps", r.steps()},
      {"case",
       {{"wheel_profile", c.wheel_profile},
        {"rail_profile", c.rail_profile},
        {"speed_m_per_s", c.speed_m_per_s},
        {"load", spec.load() == wheelwear::v1::VEHICLE_LOAD_FULL ? "full" : "empty"},
        {"fra_class", c.fra_class},
        {"amplitude_multiplier", c.amplitude_multiplier},
        {"alignment_scale", c.alignment_scale},
        {"seed", c.seed},
        {"time_step_s", c.time_step_s},
        {"geometry_refresh_interval_s", c.geometry_refresh_interval_s},
        {"contact_patches_per_wheel", c.contact_patches_per_wheel},
        {"contact_model", c.contact_model},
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
  for (int w = 0; w < 4; ++w) k["wheel_profiles"][WheelName(w)] = c.wheel_profiles[w];
  k["rail_profiles"] = {{"left", c.rail_profiles[0]}, {"right", c.rail_profiles[1]}};
  for (int w = 0; w < 4; ++w) k["wheel_radii_m"][WheelName(w)] = c.wheel_radii_m[w];
  // A life's operating cases, their shares as fractions of the mileage.
  if (!c.operating_cases.empty()) {
    nlohmann::json cases = nlohmann::json::array();
    for (const api::CaseFacts::OperatingCase& o : c.operating_cases) {
      cases.push_back({{"name", o.name},
                       {"share", o.share},
                       {"load", o.full_load ? "full" : "empty"},
                       {"speed_m_per_s", o.speed_m_per_s},
                       {"friction_coefficient", o.friction_coefficient},
                       {"time_step_s", o.time_step_s}});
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
    wheels[WheelName(static_cast<int>(x.wheel()) - 1)] = {
        {"relative_wear_rate", x.relative_wear_rate()},
        {"wear_rate_m3_per_m", x.wear_rate_m3_per_m()},
        {"wear_rate_m3_per_s", x.wear_rate_m3_per_s()},
        {"wear_rate_m3_per_m_sliding", x.wear_rate_m3_per_m_sliding()},
        {"profile_changes", x.profile_changes()},
        {"volume_m3", x.volume_m3()},
        {"work_j", x.work_j()},
        {"sliding_distance_m", x.sliding_distance_m()}};
    auto& wheel = wheels[WheelName(static_cast<int>(x.wheel()) - 1)];
    for (const auto& l : x.laws()) {
      wheel["laws"][api::WearLawName(l.law())] = {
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
  summary["wear"] = {{"driving_law", c.driving_law},
                     {"scale_factor", c.scale_factor},
                     {"wear_index_m2_per_n", c.wear_index_m2_per_n},
                     {"update_threshold_m3", c.update_threshold_m3}};
  return summary;
}

}  // namespace wheelwear::client
