// FASTSIM's accuracy against the exact theory of rolling (sim/contact/exact_rolling.h) on 104
// Hertzian cases: a/b = 0.5, 1, 2, 5 (c = sqrt(a b) = 6 mm, N = 80 kN, mu = 0.3, G = 82 GPa,
// nu = 0.28), 26 combinations of creepage and spin each, from the nearly linear to full slip.
//
//   contact_accuracy write FILE [n]   solves the exact theory for every case on n and 2n square
//                                     elements across the shorter axis (default 20) and writes
//                                     the extrapolation 2 F(2n) - F(n) (about 3 minutes for 20)
//   contact_accuracy check FILE       FASTSIM's errors against FILE, per bound and grid
//   contact_accuracy table FILE [SHAPES]
//                                     solves the exact theory on the nodes of FASTSIM's exact
//                                     correction (sim/contact/exact_correction.h) and writes
//                                     them as C++ (sim/contact/exact_correction_table.inc;
//                                     about 40 minutes on two cores); SHAPES ("0,1,11") solves
//                                     those shapes only and writes zeros for the others
//
// tests/data/exact_rolling/hertz_104.csv was written by `write` with n = 20; the unit tests read
// it (tests/unit/contact_exact_test.cc) and solve some of its rows again.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "sim/contact/exact_correction.h"
#include "sim/contact/exact_rolling.h"
#include "sim/contact/fastsim.h"
#include "sim/contact/kalker.h"
#include "tests/unit/exact_rolling_table.h"

namespace {

using namespace wheelwear::contact;

using Row = ExactRollingRow;

// Creepages in units of those at which the linear theory would reach mu N:
// xi* = 3 mu N / (G c^2 C11), eta* = 3 mu N / (G c^2 C22), phi* = 3 mu N / (G c^3 C23).
struct Normalised {
  double xi, eta, phi;
};
constexpr Normalised kCombinations[] = {
    {0.1, 0, 0},     {0.25, 0, 0},   {0.5, 0, 0}, {1, 0, 0},    {2, 0, 0},       {0, 0.1, 0},
    {0, 0.25, 0},    {0, 0.5, 0},    {0, 1, 0},   {0, 2, 0},    {0.25, 0.25, 0}, {0.5, 0.5, 0},
    {1, 1, 0},       {0, 0, 0.25},   {0, 0, 0.5}, {0, 0, 1},    {0, 0, 2},       {0, 0.25, 0.25},
    {0, 0.5, 0.5},   {0, 0.5, -0.5}, {0, 1, 1},   {0, 1, -0.5}, {0.5, 0, 0.5},   {1, 0, 1},
    {0.5, 0.5, 0.5}, {0.25, 0.5, -1}};

std::vector<Row> Cases(int n) {
  std::vector<Row> rows;
  for (double a_over_b : {0.5, 1.0, 2.0, 5.0}) {
    const double c = 6e-3, g = 82e9, nu = 0.28, mu = 0.3, load = 80e3;
    const KalkerCoefficients k = CalcKalkerCoefficients(a_over_b, nu);
    for (const Normalised& q : kCombinations) {
      Row r;
      r.in.a_m = c * std::sqrt(a_over_b);
      r.in.b_m = c / std::sqrt(a_over_b);
      r.in.normal_force_n = load;
      r.in.friction_coefficient = mu;
      r.in.shear_modulus_pa = g;
      r.in.poisson_ratio = nu;
      r.in.creep_x = q.xi * 3 * mu * load / (g * c * c * k.c11);
      r.in.creep_y = q.eta * 3 * mu * load / (g * c * c * k.c22);
      r.in.spin_per_m = q.phi * 3 * mu * load / (g * c * c * c * k.c23);
      const ExactRollingGrid grid = SquareGrid(r.in.a_m, r.in.b_m, n);
      r.nx = grid.nx;
      r.ny = grid.ny;
      rows.push_back(r);
    }
  }
  return rows;
}

int Write(const char* path, int n) {
  std::vector<Row> rows = Cases(n);
  std::ofstream out(path);
  out << "# The exact theory of steady rolling (wheelwear sim/contact/exact_rolling.h) on 104\n"
         "# Hertzian cases, written by `bench/contact_accuracy write` with n = "
      << n
      << ": forces extrapolated\n"
         "# from nx x ny and 2nx x 2ny elements, 2 F(2n) - F(n); refinement = |F(2n) - F(n)| / "
         "(mu N).\n"
         "a_m,b_m,normal_force_n,friction_coefficient,shear_modulus_pa,poisson_ratio,creep_x,"
         "creep_y,spin_per_m,nx,ny,fx_n,fy_n,mz_n_m,refinement\n";
  char line[512];
  for (size_t i = 0; i < rows.size(); ++i) {
    Row& r = rows[i];
    if (!SolveRow(&r)) {
      std::fprintf(stderr, "case %zu did not converge\n", i);
      return 1;
    }
    std::snprintf(line, sizeof line,
                  "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%d,%.9g,%.9g,%.9g,%.4f\n",
                  r.in.a_m, r.in.b_m, r.in.normal_force_n, r.in.friction_coefficient,
                  r.in.shear_modulus_pa, r.in.poisson_ratio, r.in.creep_x, r.in.creep_y,
                  r.in.spin_per_m, r.nx, r.ny, r.fx_n, r.fy_n, r.mz_n_m, r.refinement);
    out << line;
    std::fprintf(stderr, "%zu/%zu\n", i + 1, rows.size());
  }
  return out ? 0 : 1;
}

int Check(const char* path) {
  const std::vector<Row> rows = ReadExactRollingTable(path);
  if (rows.empty()) {
    std::fprintf(stderr, "%s: no cases\n", path);
    return 1;
  }
  std::printf("%zu cases; force error |F - F_exact| / (mu N), spin moment error / (mu N c)\n",
              rows.size());
  const double count = static_cast<double>(rows.size());
  for (FastsimCorrection correction : {FastsimCorrection::kNone, FastsimCorrection::kExact}) {
    for (TractionBound bound : {TractionBound::kParabolic, TractionBound::kElliptic}) {
      for (int grid : {4, 6, 10, 20, 100}) {
        const Fastsim fastsim(grid, grid);
        double worst = 0, sum = 0, worst_mz = 0, sum_mz = 0;
        for (const Row& r : rows) {
          FastsimInput in = r.in;
          in.bound = bound;
          in.correction = correction;
          const FastsimTotals t = fastsim.CalcTotals(in);
          const double mu_n = in.friction_coefficient * in.normal_force_n;
          const double e = std::hypot(t.fx_n - r.fx_n, t.fy_n - r.fy_n) / mu_n;
          const double e_mz = std::abs(t.mz_n_m - r.mz_n_m) / (mu_n * std::sqrt(in.a_m * in.b_m));
          worst = std::max(worst, e);
          sum += e;
          worst_mz = std::max(worst_mz, e_mz);
          sum_mz += e_mz;
        }
        std::printf(
            "%-9s %-9s %3d x %-3d  force: worst %.4f mean %.4f   Mz: worst %.4f mean %.4f\n",
            correction == FastsimCorrection::kExact ? "corrected" : "FASTSIM",
            bound == TractionBound::kParabolic ? "parabolic" : "elliptic", grid, grid, worst,
            sum / count, worst_mz, sum_mz / count);
      }
    }
  }
  return 0;
}

// The coarse grid of a node's extrapolation. From a/b = 0.177 to 5.66, square elements, 16
// across the shorter axis where the patch is nearly round (a/b 0.707 and 1.414), else 12. Beyond,
// where square elements would number tens of thousands, 12 across the shorter axis and 60 along
// the longer (elements up to 9 times longer than wide; the solver converges on them).
ExactRollingGrid TableGridOf(const CorrectionNode& node, const FastsimInput& in) {
  if (node.shape >= 3 && node.shape <= 8) {
    return SquareGrid(in.a_m, in.b_m, node.shape == 5 || node.shape == 6 ? 16 : 12);
  }
  ExactRollingGrid grid;
  grid.nx = in.a_m > in.b_m ? 60 : 12;
  grid.ny = in.a_m > in.b_m ? 12 : 60;
  return grid;
}

// The node that carries the same case: level 0 is no creepage at all, and at the poles (pure
// spin) every azimuth is the same direction.
int CanonicalNode(int index) {
  CorrectionNode n = NodeOf(index);
  if (n.level == 0) n.polar = 0;
  if (n.polar == 0 || n.polar == kCorrectionPolar - 1) n.azimuth = 0;
  return NodeIndex(n);
}

// `shapes`: the shapes to solve, as "0,1,11" (empty: all); the others are written as zeros.
int Table(const char* path, const std::string& shapes) {
  std::vector<NormalisedTotals> totals(kCorrectionNodes);
  std::vector<double> refinement(kCorrectionNodes, 0);
  std::vector<int> todo;
  for (int i = 0; i < kCorrectionNodes; ++i) {
    const std::string shape = std::to_string(NodeOf(i).shape);
    const bool asked =
        shapes.empty() || ("," + shapes + ",").find("," + shape + ",") != std::string::npos;
    if (asked && CanonicalNode(i) == i && NodeOf(i).level > 0) todo.push_back(i);
  }
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  auto work = [&] {
    for (size_t k; (k = next.fetch_add(1)) < todo.size();) {
      const int i = todo[k];
      const CorrectionNode node = NodeOf(i);
      const FastsimInput in = NodeCase(node);
      const ExtrapolatedRolling r = SolveExactRollingExtrapolated(in, TableGridOf(node, in));
      if (!r.converged) failed = true;
      const double mu_n = in.friction_coefficient * in.normal_force_n;
      totals[static_cast<size_t>(i)] = {r.totals.fx_n / mu_n, r.totals.fy_n / mu_n,
                                        r.totals.mz_n_m / (mu_n * std::sqrt(in.a_m * in.b_m))};
      refinement[static_cast<size_t>(i)] = r.refinement;
      if (k % 50 == 0) std::fprintf(stderr, "%zu/%zu\n", k, todo.size());
    }
  };
  const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(work);
  for (std::thread& t : pool) t.join();
  if (failed) {
    std::fprintf(stderr, "a node did not converge\n");
    return 1;
  }
  std::ofstream out(path);
  double worst = 0;
  for (double r : refinement) worst = std::max(worst, r);
  char line[160];
  std::snprintf(line, sizeof line, "%.4f", worst);
  out << "// Kalker's exact theory of steady rolling at the nodes of FASTSIM's exact correction\n"
         "// (sim/contact/exact_correction.h), one {Fx / (mu N), Fy / (mu N), Mz / (mu N c)} per\n"
         "// node in NodeOf's order. Written by `bench/contact_accuracy table`: each node solved "
         "by\n"
         "// sim/contact/exact_rolling.h on a grid and one twice as fine each way, extrapolated,\n"
         "// 2 F(2n) - F(n): from a/b 0.177 to 5.66 n square elements across the shorter axis\n"
         "// (16 at a/b 0.707 and 1.414, else 12), beyond 12 x 60 elements; the largest\n"
         "// refinement step |F(2n) - F(n)| / (mu N) is "
      << line << ".\n";
  for (int i = 0; i < kCorrectionNodes; ++i) {
    const NormalisedTotals& t = totals[static_cast<size_t>(CanonicalNode(i))];
    std::snprintf(line, sizeof line, "{%.7g, %.7g, %.7g},\n", t.fx, t.fy, t.mz);
    out << line;
  }
  return out ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 3 && std::string(argv[1]) == "write") {
    return Write(argv[2], argc >= 4 ? std::atoi(argv[3]) : 20);
  }
  if (argc == 3 && std::string(argv[1]) == "check") return Check(argv[2]);
  if ((argc == 3 || argc == 4) && std::string(argv[1]) == "table") {
    return Table(argv[2], argc == 4 ? argv[3] : "");
  }
  std::fprintf(stderr,
               "usage: contact_accuracy write FILE [n] | check FILE | table FILE [SHAPES]\n");
  return 2;
}
