#include "client/contact_output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace wheelwear::client {

const char* CreepForceModelName(contact::FastsimCorrection correction) {
  return correction == contact::FastsimCorrection::kExact ? "fastsim-exact" : "fastsim";
}

nlohmann::json ContactToJson(const contact::ContactCase& c,
                             const contact::ContactEvaluation& evaluation,
                             const contact::FastsimField& field) {
  nlohmann::json strips = nlohmann::json::array();
  for (size_t j = 0; j < field.strip_y_m.size(); ++j) {
    strips.push_back(
        {{"y_m", field.strip_y_m[j]}, {"work_n", field.k_hat * field.strip_work_n[j]}});
  }
  return {{"fx_n", field.totals.fx_n},
          {"fy_n", field.totals.fy_n},
          {"mz_n_m", field.totals.mz_n_m},
          {"a_m", evaluation.a_m},
          {"b_m", evaluation.b_m},
          {"p0_pa", evaluation.p0_pa},
          {"work_global_n", field.totals.work_global_n},
          {"work_local_n", field.work_local_n},
          {"k_hat", field.k_hat},
          {"slip_area_fraction", field.slip_area_fraction},
          {"kalker",
           {{"c11", field.coefficients.c11},
            {"c22", field.coefficients.c22},
            {"c23", field.coefficients.c23},
            {"c33", field.coefficients.c33}}},
          {"grid", {{"nx", field.nx}, {"ny", field.ny}}},
          {"creep_force_model", CreepForceModelName(c.correction)},
          {"strips", strips}};
}

std::string ContactToTable(const contact::ContactCase& c,
                           const contact::ContactEvaluation& evaluation,
                           const contact::FastsimField& field) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line,
                "contact patch  a = %.4f mm (rolling), b = %.4f mm, a/b = %.3f, p0 = %.1f MPa\n",
                evaluation.a_m * 1e3, evaluation.b_m * 1e3, evaluation.a_m / evaluation.b_m,
                evaluation.p0_pa * 1e-6);
  out << line;
  std::snprintf(line, sizeof line, "creepages      xi = %.6g, eta = %.6g, phi = %.6g 1/m\n",
                c.creep_x, c.creep_y, c.spin_per_m);
  out << line;
  std::snprintf(line, sizeof line,
                "creep forces   Fx = %.2f N, Fy = %.2f N, Mz = %.4f N m  (|F| / mu N = %.4f)\n",
                field.totals.fx_n, field.totals.fy_n, field.totals.mz_n_m,
                std::hypot(field.totals.fx_n, field.totals.fy_n) /
                    (c.friction_coefficient * c.normal_force_n));
  out << line;
  std::snprintf(line, sizeof line, "work per metre global %.6g N (J/m), local %.6g N, K-hat %.5f\n",
                field.totals.work_global_n, field.work_local_n, field.k_hat);
  out << line;
  out << (c.correction == contact::FastsimCorrection::kExact
              ? "creep model    FASTSIM, its forces and moment corrected to Kalker's exact theory\n"
              : "creep model    FASTSIM, as the thesis ran it\n");
  std::snprintf(line, sizeof line, "slip area      %.1f %% of the patch, grid %d x %d\n",
                100.0 * field.slip_area_fraction, field.nx, field.ny);
  out << line;
  std::snprintf(line, sizeof line, "Kalker         C11 %.4f  C22 %.4f  C23 %.4f  C33 %.4f\n",
                field.coefficients.c11, field.coefficients.c22, field.coefficients.c23,
                field.coefficients.c33);
  out << line;
  out << "work by lateral strip (K-hat applied, (4.18)):\n        y (mm)      work (N)\n";
  for (size_t j = 0; j < field.strip_y_m.size(); ++j) {
    std::snprintf(line, sizeof line, "  %12.4f  %12.6g\n", field.strip_y_m[j] * 1e3,
                  field.k_hat * field.strip_work_n[j]);
    out << line;
  }
  return out.str();
}

Figure ContactMapFigure(const contact::ContactCase& c, const contact::ContactEvaluation& evaluation,
                        const contact::FastsimField& field) {
  Figure figure;
  char title[256];
  std::snprintf(title, sizeof title,
                "Contact patch: xi %.4g, eta %.4g, phi %.4g 1/m, a/b %.2f, mu %.2f, N %.0f N",
                c.creep_x, c.creep_y, c.spin_per_m, evaluation.a_m / evaluation.b_m,
                c.friction_coefficient, c.normal_force_n);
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
  for (size_t k = 0; k < field.work_n.size(); ++k) {
    max_density = std::max(max_density, field.work_n[k] / field.area_m2[k]);
  }
  char note[128];
  std::snprintf(note, sizeof note, "white 0 to dark red %.4g N/m^2 (J per m rolled per m^2)",
                max_density * field.k_hat);
  work.note = note;
  const double dy = 2.0 / field.ny;
  for (size_t k = 0; k < field.work_n.size(); ++k) {
    const double xa = field.x_m[k] / evaluation.a_m;
    const double yb = field.y_m[k] / evaluation.b_m;
    const double half_row = std::sqrt(std::max(0.0, 1 - yb * yb)) / field.nx;  // dx/2 over a
    Cell cell{xa - half_row, xa + half_row, yb - dy / 2, yb + dy / 2,
              field.slipping[k] ? "#c0392b" : "#f5d6a8"};
    slip.cells.push_back(cell);
    cell.color = HeatColor(max_density > 0 ? field.work_n[k] / field.area_m2[k] / max_density : 0);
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
  for (size_t j = 0; j < field.strip_y_m.size(); ++j) {
    s.x.push_back(field.strip_y_m[j] * 1e3);
    s.y.push_back(field.k_hat * field.strip_work_n[j]);
  }
  strips.series.push_back(s);

  Panel traction;
  traction.title = "Traction along the central strip";
  traction.x_label = "x / a (rolling direction)";
  traction.y_label = "traction on the wheel (MPa)";
  const size_t mid = static_cast<size_t>(field.ny / 2);
  Series tx{"px", "#d62728", {}, {}, false};
  Series ty{"py", "#2ca02c", {}, {}, false};
  Series bound{"|p| where slipping (on the bound)", "#7f7f7f", {}, {}, true};
  for (int i = 0; i < field.nx; ++i) {
    const size_t k = mid * static_cast<size_t>(field.nx) + static_cast<size_t>(i);
    const double xa = field.x_m[k] / evaluation.a_m;
    tx.x.push_back(xa);
    ty.x.push_back(xa);
    bound.x.push_back(xa);
    tx.y.push_back(field.px_pa[k] * 1e-6);
    ty.y.push_back(field.py_pa[k] * 1e-6);
    bound.y.push_back(std::hypot(field.px_pa[k], field.py_pa[k]) * 1e-6 *
                      (field.slipping[k] ? 1.0 : std::numeric_limits<double>::quiet_NaN()));
  }
  traction.series = {tx, ty, bound};
  figure.panels = {slip, work, strips, traction};
  return figure;
}

}  // namespace wheelwear::client
