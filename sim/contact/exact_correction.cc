#include "sim/contact/exact_correction.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <memory>
#include <mutex>
#include <numbers>
#include <tuple>
#include <utility>

#include "sim/contact/kalker.h"
#include "sim/core/constants.h"
#include "sim/core/kept.h"

namespace wheelwear::contact {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr double kNodeAngleStep = 15 * kDegree;
constexpr double kFullSlipTau = 1000;

constexpr double kLevelStep = 0.1;

double ShapeAt(int k) { return std::exp2(k - 5.5); }
// t = tau / (1 + tau) at level l: kLevelStep l, and the last (full slip) at tau = 1000.
double LevelAt(int l) {
  return l == kCorrectionLevels - 1 ? kFullSlipTau / (1 + kFullSlipTau) : kLevelStep * l;
}
// The level axis' fractional index of t.
double LevelIndex(double t) {
  const int last = kCorrectionLevels - 1;
  const double before = LevelAt(last - 1);
  return t <= before ? t / kLevelStep : (last - 1) + (t - before) / (LevelAt(last) - before);
}

constexpr NormalisedTotals kExact[kCorrectionNodes] = {
#include "sim/contact/exact_correction_table.inc"
};

// Lower node and weight of the upper one along an axis of `count` nodes at unit spacing.
struct Axis {
  int lower;
  double weight;
};
Axis AxisAt(double index, int count) {
  // Written so that NaN goes to the first node: converting it to int would be undefined.
  index = index > 0 ? std::min(index, static_cast<double>(count - 1)) : 0.0;
  const int lower = std::min(static_cast<int>(index), count - 2);
  return {lower, index - lower};
}

}  // namespace

const NormalisedTotals* ExactNodeTotals() { return kExact; }

ExactCorrection::ExactCorrection(int nx, int ny, TractionBound bound) : delta_(kCorrectionNodes) {
  const Fastsim fastsim(nx, ny);
  for (int i = 0; i < kCorrectionNodes; ++i) {
    const CorrectionNode node = NodeOf(i);
    if (node.level == 0) continue;
    FastsimInput in = NodeCase(node);
    in.bound = bound;
    const FastsimTotals t = fastsim.CalcTotals(in);
    const double mu_n = in.friction_coefficient * in.normal_force_n;
    const double c = std::sqrt(in.a_m * in.b_m);
    const double level = LevelAt(node.level);
    delta_[static_cast<size_t>(i)] = {(kExact[i].fx - t.fx_n / mu_n) / level,
                                      (kExact[i].fy - t.fy_n / mu_n) / level,
                                      (kExact[i].mz - t.mz_n_m / (mu_n * c)) / level};
  }
  // No creepage: FASTSIM's forces are the linear theory's (C11, C22, C23), so their correction
  // is of second order and its quotient by t vanishes; its spin moment's is of first order (its
  // linear part is not C33's), and the quotient is taken as the first level's.
  for (int i = 0; i < kCorrectionNodes; ++i) {
    const CorrectionNode node = NodeOf(i);
    if (node.level != 0) continue;
    const int first = NodeIndex({node.shape, 1, node.polar, node.azimuth});
    delta_[static_cast<size_t>(i)] = {0, 0, delta_[static_cast<size_t>(first)].mz};
  }
}

namespace {

using CorrectionKey = std::tuple<int, int, TractionBound>;
using KeptCorrection = std::pair<CorrectionKey, std::shared_ptr<const ExactCorrection>>;

// The process's corrections, oldest first.
struct Made {
  std::mutex mutex;
  std::deque<KeptCorrection> kept;  // under mutex
};
Made& ProcessMade() {
  static Made made;
  return made;
}

}  // namespace

const ExactCorrection& ExactCorrection::For(int nx, int ny, TractionBound bound) {
  const CorrectionKey key{nx, ny, bound};
  // The thread's last ones first, without the lock: a simulation asks for the same grid at every
  // evaluation. A thread's entry shares the correction, so that the process may drop it.
  return *KeptPerThread<KeptCorrection, 2>(
              [&](const KeptCorrection& e) { return e.first == key; },
              [&] {
                Made& made = ProcessMade();
                const std::lock_guard<std::mutex> lock(made.mutex);
                for (const KeptCorrection& e : made.kept) {
                  if (e.first == key) return e;
                }
                if (made.kept.size() == static_cast<size_t>(kKeptCorrections)) {
                  made.kept.pop_front();
                }
                made.kept.emplace_back(key, std::make_shared<const ExactCorrection>(nx, ny, bound));
                return made.kept.back();
              })
              .second;
}

int ExactCorrection::KeptCount() {
  Made& made = ProcessMade();
  const std::lock_guard<std::mutex> lock(made.mutex);
  return static_cast<int>(made.kept.size());
}

FastsimTotals ExactCorrection::Corrected(const FastsimTotals& fastsim, const FastsimInput& in,
                                         const KalkerCoefficients& k) const {
  const double mu_n = in.friction_coefficient * in.normal_force_n;
  const double c = std::sqrt(in.a_m * in.b_m);
  const double unit = 3 * mu_n / in.shear_modulus_pa;
  double xi = in.creep_x * c * c * k.c11 / unit;
  double eta = in.creep_y * c * c * k.c22 / unit;
  double phi = in.spin_per_m * c * c * c * k.c23 / unit;
  // Every evaluation passes here: the plain square root, and hypot (slower, no overflow) only
  // where the squares overflow (creepages near the largest double).
  double tau = std::sqrt(xi * xi + eta * eta + phi * phi);
  if (std::isinf(tau)) tau = std::hypot(xi, eta, phi);
  // A creepage too large for a double (a speed near zero) has no direction to interpolate in:
  // the contact is in full slip, and FASTSIM's totals are kept.
  if (!(tau > 0) || !std::isfinite(tau) || !(mu_n > 0)) return fastsim;
  // Fold into xi >= 0, eta >= 0 (the header's symmetries), and unfold the result.
  const double sign_y = eta < 0 ? -1.0 : 1.0;
  eta *= sign_y;
  phi *= sign_y;
  const double sign_x = xi < 0 ? -1.0 : 1.0;
  xi *= sign_x;

  const Axis shape = AxisAt(std::log2(in.a_m / in.b_m) + 5.5, kCorrectionShapes);
  const double t = tau / (1 + tau);
  const Axis level = AxisAt(LevelIndex(t), kCorrectionLevels);
  const Axis polar =
      AxisAt(std::acos(std::clamp(phi / tau, -1.0, 1.0)) / kNodeAngleStep, kCorrectionPolar);
  const Axis azimuth = AxisAt(std::atan2(eta, xi) / kNodeAngleStep, kCorrectionAzimuth);
  NormalisedTotals d;
  for (int corner = 0; corner < 16; ++corner) {
    const int bs = corner & 1, bl = (corner >> 1) & 1, bp = (corner >> 2) & 1,
              ba = (corner >> 3) & 1;
    const double w =
        (bs ? shape.weight : 1 - shape.weight) * (bl ? level.weight : 1 - level.weight) *
        (bp ? polar.weight : 1 - polar.weight) * (ba ? azimuth.weight : 1 - azimuth.weight);
    if (w == 0) continue;
    const NormalisedTotals& n = delta_[static_cast<size_t>(
        NodeIndex({shape.lower + bs, level.lower + bl, polar.lower + bp, azimuth.lower + ba}))];
    d.fx += w * n.fx;
    d.fy += w * n.fy;
    d.mz += w * n.mz;
  }
  FastsimTotals out = fastsim;
  out.fx_n += sign_x * t * d.fx * mu_n;
  out.fy_n += sign_y * t * d.fy * mu_n;
  out.mz_n_m += sign_y * t * d.mz * mu_n * c;
  out.work_global_n = -(out.fx_n * in.creep_x + out.fy_n * in.creep_y + out.mz_n_m * in.spin_per_m);
  return out;
}

CorrectionNode NodeOf(int index) {
  CorrectionNode n;
  n.azimuth = index % kCorrectionAzimuth;
  index /= kCorrectionAzimuth;
  n.polar = index % kCorrectionPolar;
  index /= kCorrectionPolar;
  n.level = index % kCorrectionLevels;
  n.shape = index / kCorrectionLevels;
  return n;
}

int NodeIndex(const CorrectionNode& n) {
  return ((n.shape * kCorrectionLevels + n.level) * kCorrectionPolar + n.polar) *
             kCorrectionAzimuth +
         n.azimuth;
}

FastsimInput NodeCase(const CorrectionNode& node) {
  const double a_over_b = ShapeAt(node.shape);
  const double c = 6e-3, load = 80e3, mu = 0.3;
  FastsimInput in;
  in.a_m = c * std::sqrt(a_over_b);
  in.b_m = c / std::sqrt(a_over_b);
  in.normal_force_n = load;
  in.friction_coefficient = mu;
  in.shear_modulus_pa = constants::kSteelShearModulus_pa;
  in.poisson_ratio = constants::kSteelPoissonRatio;
  const double t = LevelAt(node.level);
  // The full-slip level at kFullSlipTau itself, as the table was solved (t / (1 - t) would
  // round it).
  const double tau = node.level == kCorrectionLevels - 1 ? kFullSlipTau : t / (1 - t);
  const double theta = node.polar * kNodeAngleStep, alpha = node.azimuth * kNodeAngleStep;
  const KalkerCoefficients k = CalcKalkerCoefficients(a_over_b, in.poisson_ratio);
  const double unit = 3 * mu * load / in.shear_modulus_pa;
  in.creep_x = tau * std::sin(theta) * std::cos(alpha) * unit / (c * c * k.c11);
  in.creep_y = tau * std::sin(theta) * std::sin(alpha) * unit / (c * c * k.c22);
  in.spin_per_m = tau * std::cos(theta) * unit / (c * c * c * k.c23);
  return in;
}

}  // namespace wheelwear::contact
