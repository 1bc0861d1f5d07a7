// FASTSIM: Kalker's simplified theory of rolling contact (Kalker 1982, "A fast algorithm for the
// simplified theory of rolling contact", Vehicle System Dynamics 11), with the flexibilities of
// the thesis (2.32)-(2.34)
//   L1 = 8 a / (3 C11 G),  L2 = 8 a / (3 C22 G),  L3 = pi a sqrt(a/b) / (4 C23 G),
// the spin moment (2.12)/(2.50), and the local outputs the wear model needs: tractions, slips,
// the slip/adhesion map and the frictional work per cell (4.9), summed along x for each lateral
// strip (4.18), the global work (4.7), the local total (4.10) and their ratio K-hat (4.12).
//
// Signs are Kalker's: creepages xi (creep_x), eta (creep_y) and spin phi (spin_per_m) of the
// wheel relative to the rail; tractions are those the rail exerts on the wheel, so that
// Fx = -G c^2 C11 xi in the linear limit. The rigid slip is (xi - phi y, eta + phi x)
// (docs/model.md: Kalker's w_y = xi_y + phi x, not the thesis' (2.25)). Rolling runs towards +x:
// material enters the patch at the leading edge x = +a(y) with zero traction.
//
// Discretisation: ny strips of equal width in y; each strip has nx cells of equal length. The
// traction is held at cell centres; from one centre to the next the adhesion update
//   p(x - h) = p(x) - h (xi/L1 - phi y/L3, eta/L2 + phi x_mid/L3)
// integrates the rigid slip exactly (it is linear in x). A traction beyond the bound g = mu p_z is
// brought back onto it (slip) so that it opposes the slip s = D (w - dp/h), D = diag(L1, L2),
// exactly: Kalker's radial scaling when L1 = L2, its anisotropic generalisation otherwise (with
// radial scaling and L1 != L2 the saturated force would not oppose the creepage, and the local
// work would not add up to the global). The slip is zero in adhesion.
#pragma once

#include <cstdint>
#include <vector>

#include "sim/contact/kalker.h"

namespace wheelwear::contact {

enum class TractionBound {
  kParabolic,  // Kalker's: mu 2N/(pi a b) (1 - x^2/a^2 - y^2/b^2)
  kElliptic,   // mu times the Hertz pressure 3N/(2 pi a b) sqrt(1 - x^2/a^2 - y^2/b^2)
};

// FASTSIM as Kalker wrote it (the thesis' three flexibilities), or with its totals corrected to
// Kalker's exact theory (sim/contact/exact_correction.h): the forces and spin moment the exact
// theory gives, and the local work scaled to their global work by K-hat.
enum class FastsimCorrection { kNone, kExact };

struct FastsimInput {
  double a_m = 0;  // semi-axis in the rolling direction
  double b_m = 0;  // lateral semi-axis
  double normal_force_n = 0;
  double friction_coefficient = 0;
  double creep_x = 0;     // longitudinal creepage xi
  double creep_y = 0;     // lateral creepage eta
  double spin_per_m = 0;  // spin creepage phi, 1/m
  double shear_modulus_pa = 0;
  double poisson_ratio = 0.3;
  TractionBound bound = TractionBound::kParabolic;
  FastsimCorrection correction = FastsimCorrection::kNone;
};

struct FastsimTotals {
  double fx_n = 0;
  double fy_n = 0;
  double mz_n_m = 0;
  // -(Fx xi + Fy eta + Mz phi), the work per unit distance rolled (4.7 divided by V dt), in N.
  double work_global_n = 0;
};

// The local outputs of one evaluation, cell by cell (index j * nx + i: strip j from y = -b,
// cell i from the leading edge). Allocated once; evaluations write into it.
struct FastsimField {
  FastsimField(int nx, int ny);

  int nx;
  int ny;
  std::vector<double> x_m;  // cell centres
  std::vector<double> y_m;
  std::vector<double> area_m2;
  std::vector<double> px_pa;  // tractions on the wheel
  std::vector<double> py_pa;
  std::vector<double> slip_x;  // slip velocity over rolling speed, dimensionless
  std::vector<double> slip_y;
  std::vector<std::uint8_t> slipping;  // 1 in the slip region, 0 in adhesion
  std::vector<double> work_n;          // frictional work per unit distance rolled (4.9), N
  std::vector<double> strip_y_m;       // strip centres
  std::vector<double> strip_work_n;    // work summed along x per strip (4.18 before K-hat)

  FastsimTotals totals;
  KalkerCoefficients coefficients;
  double work_local_n = 0;  // sum of work_n (4.10)
  // work_global_n / work_local_n (4.12); 1 without slip. With the exact correction the global
  // work is the corrected forces', so that the local work times K-hat adds up to it.
  double k_hat = 1;
  double slip_area_fraction = 0;
};

// A patch of any shape, strip by strip, as a non-Hertzian patch model gives it
// (sim/contact/kik_piotrowski.h): ny strips of equal width across y, strip j centred at y_m[j]
// (measured from the point the creepages refer to) and reaching x = +/-half_length_m[j], the
// pressure semi-elliptic along x with peak_pressure_pa[j] at x = 0. The flexibilities L1-L3 are
// those of an equivalent ellipse with the patch's area and its length-to-width ratio.
struct StripPatch {
  std::vector<double> y_m;
  std::vector<double> half_length_m;
  std::vector<double> peak_pressure_pa;
  double strip_width_m = 0;
  double equivalent_a_m = 0;  // rolling direction
  double equivalent_b_m = 0;
  // Each strip's rolling radius less the reference point's and less its linear part,
  // r(y) - r(0) - r'(0) y (empty: none). The spin carries the linear part; this remainder, a
  // curved or two-lobed patch's, gives each strip its own longitudinal creepage,
  // -rolling_rate_per_m times it (StripPatchInput).
  std::vector<double> rolling_radius_offset_m;
  int strips() const { return static_cast<int>(y_m.size()); }
};

struct StripPatchInput {
  const StripPatch* patch = nullptr;  // with as many strips as the Fastsim's ny
  double friction_coefficient = 0;
  double creep_x = 0;
  double creep_y = 0;
  double spin_per_m = 0;
  double shear_modulus_pa = 0;
  double poisson_ratio = 0.3;
  // The wheel's turning rate over the rolling speed, Omega / V (1/m): with the patch's
  // rolling_radius_offset_m, strip j's creepage is creep_x - rolling_rate_per_m * offset_j
  // (xi = (V - Omega r) / V). 0: one creepage for the whole patch.
  double rolling_rate_per_m = 0;
  // No exact correction here: its table is of Hertzian patches (docs/model.md, "FASTSIM
  // corrected to the exact theory").
};

// The rolling of `in` (friction, creepages, material) on `patch` instead of in's ellipse.
StripPatchInput OnPatch(const FastsimInput& in, const StripPatch& patch);

// The kernel that runs: one strip after another, or four strips at a time where the CPU has AVX2
// (chosen at run time). Both give the same results to the bit; kAuto takes the faster one the
// CPU has, and kScalar is kept for the tests and for CPUs without AVX2.
enum class FastsimKernel { kAuto, kScalar };

class Fastsim {
 public:
  // nx, ny >= 1: cells per strip and strips.
  Fastsim(int nx, int ny, FastsimKernel kernel = FastsimKernel::kAuto);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  bool vectorized() const { return vector_; }  // four strips at a time
  static bool Avx2Available();

  // Totals only, for the dynamics' right-hand side. Allocates nothing.
  FastsimTotals CalcTotals(const FastsimInput& input) const;
  // Totals and every local output, into `field` (made with this grid). Allocates nothing.
  void CalcField(const FastsimInput& input, FastsimField* field) const;
  // The same on a patch of any shape, the traction bound mu p(x, y) of its pressure. A patch
  // that is the Hertz ellipse, strip by strip, gives CalcField's elliptic-bound results.
  FastsimTotals CalcTotals(const StripPatchInput& input) const;
  void CalcField(const StripPatchInput& input, FastsimField* field) const;

 private:
  int nx_;
  int ny_;
  bool vector_;
};

}  // namespace wheelwear::contact
