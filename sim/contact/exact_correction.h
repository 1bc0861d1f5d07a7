// The exact theory's correction to FASTSIM's totals (docs/model.md, "FASTSIM corrected to the
// exact theory"). Kalker's exact theory of steady rolling (sim/contact/exact_rolling.h) was
// solved once, offline, on a grid of Hertzian cases in normalised form; the solutions are
// compiled into the library (exact_correction_table.inc, written by `bench/contact_accuracy
// table`). For a FASTSIM grid and bound, FASTSIM is evaluated on the same nodes, and the
// difference exact - FASTSIM, over t below, is interpolated multilinearly at the case's
// normalised creepages and multiplied by t: the corrected totals equal the exact theory's at
// every node on any grid, and the forces' correction stays of second order in the creepage, as
// it is (FASTSIM's linear theory is Kalker's).
//
// Normalised form: forces over mu N, the spin moment over mu N c (c = sqrt(a b)), and the
// creepages in units of those at which the linear theory reaches mu N,
//   xi' = G c^2 C11 xi / (3 mu N),  eta' = G c^2 C22 eta / (3 mu N),  phi' = G c^3 C23 phi / (3 mu
//   N),
// in which the exact solution depends only on a/b (and weakly on nu, whose part the C_ij
// carry). The symmetries of rolling fold every case into xi' >= 0, eta' >= 0: mirroring y turns
// (xi, eta, phi) into (xi, -eta, -phi) and Fy, Mz change sign; reversing every creepage reverses
// every force.
//
// Nodes: a/b = 2^(k - 5.5), k = 0..11 (0.022 .. 45), clamped outside; the creepage's size as
// t = tau / (1 + tau), tau = |(xi', eta', phi')|, t = 0, 0.1, .., 1 (t = 1: full slip); its
// direction by the angle theta from the phi' axis (0 .. 180 deg) and the angle alpha from the
// xi' axis towards eta' (0 .. 90 deg), both every 15 deg.
#pragma once

#include <cstddef>
#include <vector>

#include "sim/contact/fastsim.h"

namespace wheelwear::contact {

inline constexpr int kCorrectionShapes = 12;
inline constexpr int kCorrectionLevels = 11;
inline constexpr int kCorrectionPolar = 13;
inline constexpr int kCorrectionAzimuth = 7;
inline constexpr int kCorrectionNodes =
    kCorrectionShapes * kCorrectionLevels * kCorrectionPolar * kCorrectionAzimuth;

// Node n = ((shape * levels + level) * polar + theta) * azimuth + alpha.
struct CorrectionNode {
  int shape = 0, level = 0, polar = 0, azimuth = 0;
};
CorrectionNode NodeOf(int index);
int NodeIndex(const CorrectionNode& node);
// The case a node stands for: c = 6 mm, N = 80 kN, mu = 0.3, steel's G and nu (any other
// choice gives the same normalised solution); level 10 (full slip) at tau = 1000.
FastsimInput NodeCase(const CorrectionNode& node);

// Exact normalised totals at one node: Fx / (mu N), Fy / (mu N), Mz / (mu N c).
struct NormalisedTotals {
  double fx = 0, fy = 0, mz = 0;
};

// The largest FASTSIM grid (cells) the correction is made for, and how many grids a process keeps.
inline constexpr int kMaxCorrectedGridCells = 10000;
inline constexpr int kKeptCorrections = 8;

// The correction for one FASTSIM grid and traction bound: exact - FASTSIM at every node.
class ExactCorrection {
 public:
  // Made once per grid and bound (12,012 FASTSIM evaluations: 8 ms at 6 x 6, 56 ms at 20 x 20,
  // about 0.3 s at kMaxCorrectedGridCells). A process keeps the last kKeptCorrections made, so
  // that requests over many grids cannot fill its memory (each is 290 kB), and each thread its
  // last two. The reference holds until the thread's next call for another grid; thread-safe.
  static const ExactCorrection& For(int nx, int ny, TractionBound bound);
  // How many the process keeps now (at most kKeptCorrections).
  static int KeptCount();

  // `fastsim` is FASTSIM's result for the rolling `in` (its ellipse, load, friction, material and
  // creepages) with `coefficients` its Kalker coefficients; returns it corrected, work_global_n
  // recomputed from the corrected forces. Shapes beyond the nodes take the end node's correction.
  FastsimTotals Corrected(const FastsimTotals& fastsim, const FastsimInput& in,
                          const KalkerCoefficients& coefficients) const;

  // The correction at a node, over the node's t.
  const NormalisedTotals& AtNode(int index) const { return delta_[static_cast<size_t>(index)]; }

  ExactCorrection(int nx, int ny, TractionBound bound);

 private:
  std::vector<NormalisedTotals> delta_;
};

// The exact theory's solution at every node, compiled in.
const NormalisedTotals* ExactNodeTotals();

}  // namespace wheelwear::contact
