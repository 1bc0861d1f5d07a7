#include "client/contact_output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "api/contact.h"

namespace wheelwear::client {

nlohmann::json ContactToJson(const wheelwear::v1::EvaluateContactResponse& r) {
  nlohmann::json strips = nlohmann::json::array();
  for (const auto& strip : r.strips()) {
    strips.push_back({{"y_m", strip.y_m()}, {"work_n", strip.work_n()}});
  }
  nlohmann::json j = {{"fx_n", r.fx_n()},
                      {"fy_n", r.fy_n()},
                      {"mz_n_m", r.mz_n_m()},
                      {"a_m", r.a_m()},
                      {"b_m", r.b_m()},
                      {"p0_pa", r.p0_pa()},
                      {"work_global_n", r.work_global_n()},
                      {"work_local_n", r.work_local_n()},
                      {"k_hat", r.k_hat()},
                      {"slip_area_fraction", r.slip_area_fraction()},
                      {"kalker",
                       {{"c11", r.kalker().c11()},
                        {"c22", r.kalker().c22()},
                        {"c23", r.kalker().c23()},
                        {"c33", r.kalker().c33()}}},
                      {"grid", {{"nx", r.grid_nx()}, {"ny", r.grid_ny()}}},
                      {"creep_force_model", api::CreepForceModelName(r.creep_force_model())},
                      {"strips", strips}};
  if (r.has_exact()) {
    const wheelwear::v1::ExactRolling& x = r.exact();
    j["exact"] = {{"fx_n", x.fx_n()},
                  {"fy_n", x.fy_n()},
                  {"mz_n_m", x.mz_n_m()},
                  {"work_global_n", x.work_global_n()},
                  {"slip_area_fraction", x.slip_area_fraction()},
                  {"elements_across", x.elements_across()},
                  {"refinement", x.refinement()},
                  {"fastsim_force_error", x.fastsim_force_error()}};
  }
  return j;
}

std::string ContactToTable(const wheelwear::v1::EvaluateContactRequest& request,
                           const wheelwear::v1::EvaluateContactResponse& r) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line,
                "contact patch  a = %.4f mm (rolling), b = %.4f mm, a/b = %.3f, p0 = %.1f MPa\n",
                r.a_m() * 1e3, r.b_m() * 1e3, r.a_m() / r.b_m(), r.p0_pa() * 1e-6);
  out << line;
  std::snprintf(line, sizeof line, "creepages      xi = %.6g, eta = %.6g, phi = %.6g 1/m\n",
                request.creep_x(), request.creep_y(), request.spin_per_m());
  out << line;
  std::snprintf(
      line, sizeof line,
      "creep forces   Fx = %.2f N, Fy = %.2f N, Mz = %.4f N m  (|F| / mu N = %.4f)\n", r.fx_n(),
      r.fy_n(), r.mz_n_m(),
      std::hypot(r.fx_n(), r.fy_n()) / (r.friction_coefficient() * request.normal_force_n()));
  out << line;
  std::snprintf(line, sizeof line, "work per metre global %.6g N (J/m), local %.6g N, K-hat %.5f\n",
                r.work_global_n(), r.work_local_n(), r.k_hat());
  out << line;
  out << (r.creep_force_model() == wheelwear::v1::CREEP_FORCE_MODEL_FASTSIM
              ? "creep model    FASTSIM, as the thesis ran it\n"
              : "creep model    FASTSIM, its forces and moment corrected to Kalker's exact "
                "theory\n");
  std::snprintf(line, sizeof line, "slip area      %.1f %% of the patch, grid %u x %u\n",
                100.0 * r.slip_area_fraction(), r.grid_nx(), r.grid_ny());
  out << line;
  std::snprintf(line, sizeof line, "Kalker         C11 %.4f  C22 %.4f  C23 %.4f  C33 %.4f\n",
                r.kalker().c11(), r.kalker().c22(), r.kalker().c23(), r.kalker().c33());
  out << line;
  out << "work by lateral strip (K-hat applied, (4.18)):\n        y (mm)      work (N)\n";
  for (const auto& strip : r.strips()) {
    std::snprintf(line, sizeof line, "  %12.4f  %12.6g\n", strip.y_m() * 1e3, strip.work_n());
    out << line;
  }
  if (r.has_exact()) {
    const wheelwear::v1::ExactRolling& x = r.exact();
    std::snprintf(line, sizeof line,
                  "exact theory (Kalker, half-space; %u and %u elements across, extrapolated):\n",
                  x.elements_across(), 2 * x.elements_across());
    out << line;
    std::snprintf(line, sizeof line, "  Fx %.6g N  Fy %.6g N  Mz %.6g N m  slip area %.3f\n",
                  x.fx_n(), x.fy_n(), x.mz_n_m(), x.slip_area_fraction());
    out << line;
    std::snprintf(line, sizeof line,
                  "  FASTSIM's force error %.4f mu N (the extrapolation's last step %.4f mu N)\n",
                  x.fastsim_force_error(), x.refinement());
    out << line;
  }
  return out.str();
}

Figure ContactMapFigure(const wheelwear::v1::EvaluateContactRequest& request,
                        const wheelwear::v1::EvaluateContactResponse& r) {
  Figure figure;
  char title[256];
  std::snprintf(title, sizeof title,
                "Contact patch: xi %.4g, eta %.4g, phi %.4g 1/m, a/b %.2f, mu %.2f, N %.0f N",
                request.creep_x(), request.creep_y(), request.spin_per_m(), r.a_m() / r.b_m(),
                r.friction_coefficient(), request.normal_force_n());
  figure.title = title;
  figure.columns = 2;

  Panel slip;
  slip.title = "Slip (dark) and adhesion (light), rolling towards +x";
  slip.x_label = "x / a (rolling direction)";
  slip.y_label = "y / b (lateral)";
  slip.equal_aspect = true;
  Panel work;
  work.title = "Frictional work per unit area";
  work.x_label = "x / a (rolling direction)";
  work.y_label = "y / b (lateral)";
  work.equal_aspect = true;
  double max_density = 0;
  for (const auto& cell : r.cells()) {
    max_density = std::max(max_density, cell.work_n() / cell.area_m2());
  }
  char note[128];
  std::snprintf(note, sizeof note, "white 0 to dark red %.4g N/m^2 (J per m rolled per m^2)",
                max_density * r.k_hat());
  work.note = note;
  const double dy = 2.0 / r.grid_ny();
  for (const auto& c : r.cells()) {
    const double xa = c.x_m() / r.a_m();
    const double yb = c.y_m() / r.b_m();
    const double half_row = std::sqrt(std::max(0.0, 1 - yb * yb)) / r.grid_nx();  // dx/2 over a
    Cell cell{xa - half_row, xa + half_row, yb - dy / 2, yb + dy / 2,
              c.slipping() ? "#c0392b" : "#f5d6a8"};
    slip.cells.push_back(cell);
    cell.color = HeatColor(max_density > 0 ? c.work_n() / c.area_m2() / max_density : 0);
    work.cells.push_back(cell);
  }
  Series outline{"patch edge", "#000", {}, {}, false};
  for (int t = 0; t <= 120; ++t) {
    const double angle = 2 * 3.14159265358979 * t / 120;
    outline.x.push_back(std::cos(angle));
    outline.y.push_back(std::sin(angle));
  }
  slip.series.push_back(outline);
  work.series.push_back(outline);

  Panel strips;
  strips.title = "Work summed along x by lateral strip (4.18)";
  strips.x_label = "lateral position y (mm)";
  strips.y_label = "work per unit distance rolled (N)";
  Series s{"strip work (K-hat applied)", "#1f77b4", {}, {}, false};
  for (const auto& strip : r.strips()) {
    s.x.push_back(strip.y_m() * 1e3);
    s.y.push_back(strip.work_n());
  }
  strips.series.push_back(s);

  Panel traction;
  traction.title = "Traction along the central strip";
  traction.x_label = "x / a (rolling direction)";
  traction.y_label = "traction on the wheel (MPa)";
  const int mid = static_cast<int>(r.grid_ny() / 2);
  Series tx{"px", "#d62728", {}, {}, false};
  Series ty{"py", "#2ca02c", {}, {}, false};
  Series bound{"|p| where slipping (on the bound)", "#7f7f7f", {}, {}, true};
  for (int i = 0; i < static_cast<int>(r.grid_nx()); ++i) {
    const wheelwear::v1::ContactCell& c = r.cells(mid * static_cast<int>(r.grid_nx()) + i);
    const double xa = c.x_m() / r.a_m();
    tx.x.push_back(xa);
    ty.x.push_back(xa);
    bound.x.push_back(xa);
    tx.y.push_back(c.px_pa() * 1e-6);
    ty.y.push_back(c.py_pa() * 1e-6);
    bound.y.push_back(std::hypot(c.px_pa(), c.py_pa()) * 1e-6 *
                      (c.slipping() ? 1.0 : std::numeric_limits<double>::quiet_NaN()));
  }
  traction.series = {tx, ty, bound};
  figure.panels = {slip, work, strips, traction};
  return figure;
}

}  // namespace wheelwear::client
