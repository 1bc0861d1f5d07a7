#include "client/run_outputs.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <span>
#include <utility>

#include <nlohmann/json.hpp>

#include "api/profiles.h"
#include "client/cli.h"
#include "client/summary.h"
#include "client/svg_plot.h"
#include "wheelwear/v1/names.h"

namespace wheelwear::client {
namespace {

namespace v1 = wheelwear::v1;

std::vector<double> Millimetres(const google::protobuf::RepeatedField<double>& v) {
  std::vector<double> o;
  o.reserve(static_cast<size_t>(v.size()));
  for (double x : v) o.push_back(x * 1e3);
  return o;
}

void WriteHistoryCsv(const RunRecord& h, const std::filesystem::path& file) {
  std::ofstream out(file);
  const size_t nc = h.history_columns.size();
  for (size_t i = 0; i < nc; ++i) out << (i ? "," : "") << h.history_columns[i];
  out << "\n";
  // std::to_chars prints as printf's %.9g does, several times faster.
  char buf[40];
  const size_t rows = nc > 0 ? h.history_values.size() / nc : 0;
  for (size_t r = 0; r < rows; ++r) {
    for (size_t c = 0; c < nc; ++c) {
      char* end = buf;
      if (c > 0) *end++ = ',';
      end = std::to_chars(end, buf + sizeof buf, h.history_values[r * nc + c],
                          std::chars_format::general, 9)
                .ptr;
      out.write(buf, end - buf);
    }
    out << "\n";
  }
  if (!out) throw CommandError{kExitUsage, "cannot write " + file.string()};
}

Figure LateralFigure(const RunRecord& h, const std::string& title, double onset_m) {
  const size_t nc = h.history_columns.size();
  const size_t rows = nc > 0 ? h.history_values.size() / nc : 0;
  auto column = [&](const std::string& name) {
    std::vector<double> v;
    size_t c = 0;
    while (c < nc && h.history_columns[c] != name) ++c;
    for (size_t r = 0; r < rows; ++r) v.push_back(h.history_values[r * nc + c] * 1e3);
    return v;
  };
  std::vector<double> t;
  for (double v : column("t_s")) t.push_back(v * 1e-3);
  Figure f;
  f.title = title;
  f.columns = 1;
  f.panel_width_px = 900;
  f.panel_height_px = 320;
  Panel truck{"Truck lateral displacement and rail lateral alignment (thesis Figs. 25, 28)",
              "time (s)",
              "lateral (mm)",
              {},
              {},
              false,
              ""};
  truck.series = {
      {"truck lateral Y_T", "#000000", t, column("truck_lateral_m"), false},
      {"rail alignment, front wheelset", "#1f77b4", t, column("alignment_front_m"), true},
      {"rail alignment, rear wheelset", "#d62728", t, column("alignment_rear_m"), true}};
  Panel wheelsets{
      "Front and rear wheelset lateral displacement relative to the rails (Figs. 26, 29)",
      "time (s)",
      "lateral (mm)",
      {},
      {},
      false,
      "dashed grey: flange contact onset"};
  std::vector<double> plus(t.size(), onset_m * 1e3), minus(t.size(), -onset_m * 1e3);
  wheelsets.series = {{"front wheelset", "#1f77b4", t, column("y_front_m"), false},
                      {"rear wheelset", "#d62728", t, column("y_rear_m"), false},
                      {"flange contact onset", "#999999", t, plus, true},
                      {"", "#999999", t, minus, true}};
  f.panels = {truck, wheelsets};
  return f;
}

// Consecutive profiles as files, the final worn profiles against the new ones, and the
// consecutive profiles of each wheel with the worn depth magnified (thesis Figs. 34-36). Depths
// are compared at equal lateral positions (the new profile has its own points, the worn ones
// the wear grid's). `changes` is each wheel's count of profile changes, `life` whether the
// snapshots are a life's steps.
void WriteWearOutputs(const std::vector<v1::ProfileSnapshot>& snapshots,
                      const unsigned (&changes)[4], bool life, const std::string& wheel_profile,
                      const std::string& out_dir) {
  const std::filesystem::path dir = std::filesystem::path(out_dir) / "profiles";
  std::filesystem::create_directories(dir);
  const v1::ProfileSnapshot* first[4] = {};
  const v1::ProfileSnapshot* last[4] = {};
  std::vector<const v1::ProfileSnapshot*> of[4];
  for (const v1::ProfileSnapshot& s : snapshots) {
    const int w = static_cast<int>(s.wheel()) - 1;
    if (w < 0 || w > 3) continue;
    char name[64];
    std::snprintf(name, sizeof name, "%s_%04u.txt", v1::WheelName(s.wheel()), s.sequence());
    v1::Profile p = api::SnapshotProfile(s, life);
    char source[160];
    std::snprintf(source, sizeof source,
                  "wheelwear run: wheel %s, change %u, t = %.3f s, %.1f m, %.4g m^3 removed",
                  v1::WheelName(s.wheel()), s.sequence(), s.simulated_time_s(), s.distance_m(),
                  s.wear_volume_m3());
    p.set_source(source);
    std::ofstream(dir / name) << api::ProfileText(p);
    if (first[w] == nullptr) first[w] = &s;
    last[w] = &s;
    of[w].push_back(&s);
  }
  // The worn depth, magnified so that the largest shows as 5 mm against the new profile.
  double max_depth = 0;
  for (int w = 0; w < 4; ++w) {
    if (first[w] == nullptr) continue;
    for (double d : api::WornDepthM(*first[w], *last[w])) max_depth = std::max(max_depth, d);
  }
  const double magnify = max_depth > 0 ? std::max(1.0, std::round(5e-3 / max_depth)) : 1.0;
  Figure finals;
  finals.title = "Final worn profiles against the new ones (thesis Fig. 34), " + wheel_profile;
  finals.columns = 2;
  Figure consecutive;
  char note[128];
  std::snprintf(note, sizeof note, "worn depth magnified %.0fx (largest %.3f mm)", magnify,
                max_depth * 1e3);
  consecutive.title = std::string("Consecutive wear profiles (thesis Figs. 35-36), ") + note;
  consecutive.columns = 2;
  for (int w = 0; w < 4; ++w) {
    if (first[w] == nullptr) continue;
    const std::string wheel = v1::WheelName(static_cast<v1::Wheel>(w + 1));
    Panel p{wheel + " wheel",
            "lateral y (mm)",
            "vertical z (mm)",
            {},
            {},
            false,
            std::to_string(changes[w]) + " profile changes"};
    p.series = {
        {"new", "#7f7f7f", Millimetres(first[w]->y_m()), Millimetres(first[w]->z_m()), true},
        {"worn", "#d62728", Millimetres(last[w]->y_m()), Millimetres(last[w]->z_m()), false}};
    finals.panels.push_back(p);
    Panel q{wheel + " wheel, worn depth (magnified)",
            "lateral y (mm)",
            "worn depth x magnification (mm)",
            {},
            {},
            false,
            note};
    const size_t n_lines = std::min<size_t>(of[w].size(), 12);
    for (size_t k = 0; k < n_lines; ++k) {
      const auto* s = of[w][k * (of[w].size() - 1) / std::max<size_t>(1, n_lines - 1)];
      Series line{k == 0 ? "new" : (k + 1 == n_lines ? "final" : ""),
                  HeatColor(0.2 + 0.8 * static_cast<double>(k) /
                                      static_cast<double>(std::max<size_t>(1, n_lines - 1))),
                  Millimetres(s->y_m()),
                  {},
                  false};
      for (double d : api::WornDepthM(*first[w], *s)) line.y.push_back(d * 1e3 * magnify);
      q.series.push_back(line);
    }
    consecutive.panels.push_back(q);
  }
  std::string error;
  if (!WriteSvg(finals, (std::filesystem::path(out_dir) / "profiles.svg").string(), &error) ||
      !WriteSvg(consecutive, (std::filesystem::path(out_dir) / "consecutive.svg").string(),
                &error)) {
    throw CommandError{kExitUsage, error};
  }
}

// Each law's depth (mm per 10^4 km run) along each wheel's profile: one row per wheel and profile
// element (the wheels' grids differ where they have their own profiles), as the messages come.
void WriteWearDepthCsv(const std::vector<v1::WearDepth>& depths,
                       const std::filesystem::path& file) {
  std::ofstream csv(file);
  csv << "wheel,y_m";
  for (const v1::LawDepth& l : depths.front().laws()) {
    csv << "," << api::WearLawName(l.law()) << "_mm_per_10000km";
  }
  csv << "\n";
  csv.precision(8);
  for (const v1::WearDepth& d : depths) {
    for (int i = 0; i < d.y_m_size(); ++i) {
      csv << v1::WheelName(d.wheel()) << "," << d.y_m(i);
      for (const v1::LawDepth& l : d.laws()) csv << "," << l.depth_mm_per_10000km(i);
      csv << "\n";
    }
  }
  if (!csv) throw CommandError{kExitUsage, "cannot write " + file.string()};
}

void WriteRunFiles(const RunRecord& r, const api::CaseFacts& c, const v1::JobSpec& spec,
                   const std::filesystem::path& out) {
  if (!c.dynamics_only) {
    unsigned changes[4] = {};
    for (const auto& w : r.result.wheels()) {
      const int index = static_cast<int>(w.wheel()) - 1;
      if (index >= 0 && index < 4) changes[index] = w.profile_changes();
    }
    WriteWearOutputs(r.snapshots, changes, false, c.wheel_profile, out.string());
    // A fetched run stored by an older daemon has no depths.
    if (!r.wear_depth.empty()) WriteWearDepthCsv(r.wear_depth, out / "wear_depth.csv");
  }
  WriteHistoryCsv(r, out / "history.csv");
  const nlohmann::json summary = SummaryJson(r.result, c, spec);
  std::ofstream(out / "summary.json") << summary.dump(2) << "\n";
  std::string error;
  if (!WriteSvg(
          LateralFigure(
              r,
              "Lateral dynamics: " + c.wheel_profile + " on " + c.rail_profile + ", " +
                  std::to_string(static_cast<int>(std::lround(c.speed_m_per_s / 0.44704))) + " mph",
              c.flange_contact_onset_m),
          (out / "lateral.svg").string(), &error)) {
    throw CommandError{kExitUsage, error};
  }
}

// A life case's outputs: summary.json (with `life`), life.csv (each step's measures and volumes
// per wheel), measures.svg (each measure against km) and the profiles of every step as the
// snapshots of a run (profiles/LF_0000.txt, ..., profiles.svg, consecutive.svg; a snapshot's
// sequence is its step, its distance the mileage).
void WriteLifeFiles(const RunRecord& r, const api::CaseFacts& c, const v1::JobSpec& spec,
                    const std::filesystem::path& out) {
  std::ofstream(out / "summary.json") << SummaryJson(r.result, c, spec).dump(2) << "\n";
  unsigned changes[4] = {};
  for (const v1::ProfileSnapshot& s : r.snapshots) {
    const int w = static_cast<int>(s.wheel()) - 1;
    if (w >= 0 && w < 4) changes[w] = std::max(changes[w], s.sequence());
  }
  WriteWearOutputs(r.snapshots, changes, true, c.wheel_profile, out.string());
  const std::span<const char* const> keys = api::MeasureKeys();
  std::ofstream csv(out / "life.csv");
  csv << "distance_km,wear_step_m,error_estimate_m";
  for (int w = 0; w < 4; ++w) {
    const char* wheel = v1::WheelName(static_cast<v1::Wheel>(w + 1));
    for (const char* m : keys) csv << "," << wheel << "_" << m;
    csv << "," << wheel << "_volume_m3";
  }
  csv << "\n";
  csv.precision(10);
  Figure figure;
  figure.title = "Wheel measures against mileage, " + c.wheel_profile;
  figure.columns = 2;
  const char* names[] = {"flange height Sh (mm)", "flange thickness Sd (mm)",
                         "flange slope qR (mm)", "tread hollow (mm)", "vertical flange (mm)"};
  static_assert(std::size(names) == 5, "one panel per measure");
  for (const char* name : names) {
    figure.panels.push_back({name, "distance (km)", name, {}, {}, false, ""});
  }
  const char* colors[4] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd"};
  // Per panel and wheel: the nominal line, then (sampled lives) its P10 and P90, dashed.
  for (int w = 0; w < 4; ++w) {
    const std::string name = v1::WheelName(static_cast<v1::Wheel>(w + 1));
    for (Panel& p : figure.panels) {
      p.series.push_back({name, colors[w], {}, {}});
      p.series.push_back({name + " P10", colors[w], {}, {}, true});
      p.series.push_back({name + " P90", colors[w], {}, {}, true});
    }
  }
  const std::vector<double> none(keys.size(), std::numeric_limits<double>::quiet_NaN());
  for (const v1::LifeStep& step : r.result.life().steps()) {
    csv << step.distance_km() << "," << step.wear_step_m() << "," << step.error_estimate_m();
    for (int w = 0; w < 4; ++w) {
      const v1::LifeWheel* x = &v1::LifeWheel::default_instance();  // none: unknown
      for (const auto& lw : step.wheels()) {
        if (static_cast<int>(lw.wheel()) == w + 1) x = &lw;
      }
      for (double v : x->has_measures() ? api::MeasureValues(x->measures()) : none) {
        csv << "," << v;
      }
      csv << "," << x->volume_m3();
      const std::pair<bool, const v1::WheelMeasures*> lines[3] = {
          {x->has_measures(), &x->measures()},
          {x->has_p10_measures(), &x->p10_measures()},
          {x->has_p90_measures(), &x->p90_measures()}};
      for (size_t l = 0; l < 3; ++l) {
        if (!lines[l].first) continue;
        const std::vector<double> values = api::MeasureValues(*lines[l].second);
        for (size_t k = 0; k < figure.panels.size(); ++k) {
          Series& line = figure.panels[k].series[3 * static_cast<size_t>(w) + l];
          line.x.push_back(step.distance_km());
          line.y.push_back(values[k] * 1e3);
        }
      }
    }
    csv << "\n";
  }
  if (!csv) throw CommandError{kExitUsage, "cannot write " + (out / "life.csv").string()};
  for (Panel& p : figure.panels) {
    std::erase_if(p.series, [](const Series& line) { return line.x.empty(); });
  }
  std::string error;
  if (!WriteSvg(figure, (out / "measures.svg").string(), &error)) {
    throw CommandError{kExitUsage, error};
  }
}

}  // namespace

void RunRecord::AddHistory(const v1::HistoryChunk& chunk) {
  if (history_columns.empty()) {
    history_columns.assign(chunk.columns().begin(), chunk.columns().end());
  }
  history_values.insert(history_values.end(), chunk.values().begin(), chunk.values().end());
}

void RunRecord::Add(v1::JobEvent e) {
  switch (e.event_case()) {
    case v1::JobEvent::kSnapshot:
      snapshots.push_back(std::move(*e.mutable_snapshot()));
      break;
    case v1::JobEvent::kHistory:
      AddHistory(e.history());
      break;
    case v1::JobEvent::kWearDepth:
      wear_depth.push_back(std::move(*e.mutable_wear_depth()));
      break;
    case v1::JobEvent::kResult:
      result = std::move(*e.mutable_result());
      break;
    default:
      break;
  }
}

void WriteOutputs(const RunRecord& r, const api::CaseFacts& c, const v1::JobSpec& spec,
                  const std::string& out_dir) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw CommandError{kExitUsage, "cannot create " + out_dir + ": " + ec.message()};
  if (r.result.has_life()) {
    WriteLifeFiles(r, c, spec, out_dir);
  } else {
    WriteRunFiles(r, c, spec, out_dir);
  }
}

}  // namespace wheelwear::client
