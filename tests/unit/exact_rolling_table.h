// The exact theory's reference table, tests/data/exact_rolling/hertz_104.csv: one Hertzian
// rolling case per row with its exact forces (bench/contact_accuracy writes it). Read by the
// unit tests and by the bench's `check`.
#pragma once

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sim/contact/exact_rolling.h"
#include "sim/contact/fastsim.h"

namespace wheelwear::contact {

// A rolling case on a Hertz ellipse, its creepages still zero.
inline FastsimInput RollingCase(double a_m, double b_m, double normal_force_n, double mu,
                                double shear_modulus_pa, double poisson) {
  FastsimInput in;
  in.a_m = a_m;
  in.b_m = b_m;
  in.normal_force_n = normal_force_n;
  in.friction_coefficient = mu;
  in.shear_modulus_pa = shear_modulus_pa;
  in.poisson_ratio = poisson;
  return in;
}

struct ExactRollingRow {
  FastsimInput in;
  int nx = 0, ny = 0;  // the coarser of the two grids extrapolated from
  double fx_n = 0, fy_n = 0, mz_n_m = 0;
  double refinement = 0;  // |F(2n) - F(n)| / (mu N)
};

// The row's forces, extrapolated from its nx x ny elements and twice as many each way
// (SolveExactRollingExtrapolated); false when either solve did not converge.
inline bool SolveRow(ExactRollingRow* row) {
  ExactRollingGrid coarse;
  coarse.nx = row->nx;
  coarse.ny = row->ny;
  const ExtrapolatedRolling r = SolveExactRollingExtrapolated(row->in, coarse);
  row->fx_n = r.totals.fx_n;
  row->fy_n = r.totals.fy_n;
  row->mz_n_m = r.totals.mz_n_m;
  row->refinement = r.refinement;
  return r.converged;
}

// Every data row of the file (comment lines start with '#', the header with "a_m").
inline std::vector<ExactRollingRow> ReadExactRollingTable(const std::string& path) {
  std::vector<ExactRollingRow> rows;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("a_m", 0) == 0) continue;
    ExactRollingRow r;
    char comma;
    std::istringstream s(line);
    s >> r.in.a_m >> comma >> r.in.b_m >> comma >> r.in.normal_force_n >> comma >>
        r.in.friction_coefficient >> comma >> r.in.shear_modulus_pa >> comma >>
        r.in.poisson_ratio >> comma >> r.in.creep_x >> comma >> r.in.creep_y >> comma >>
        r.in.spin_per_m >> comma >> r.nx >> comma >> r.ny >> comma >> r.fx_n >> comma >> r.fy_n >>
        comma >> r.mz_n_m >> comma >> r.refinement;
    if (s) rows.push_back(r);
  }
  return rows;
}

}  // namespace wheelwear::contact
