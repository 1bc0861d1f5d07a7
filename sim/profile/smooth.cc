#include "sim/profile/smooth.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <utility>
#include <vector>

#include "sim/core/kept.h"

namespace wheelwear::profile {

namespace {

// The last few factorizations a thread used, found by their key: the wear process smooths
// profiles of one length with one lambda again and again, and the factor depends on nothing else.
template <typename Factor, typename Key, typename Make>
std::shared_ptr<const Factor> Cached(const Key& key, Make make) {
  using Entry = std::pair<Key, std::shared_ptr<const Factor>>;
  return KeptPerThread<Entry, 4>([&](const Entry& e) { return e.first == key; },
                                 [&] {
                                   return Entry{key, std::make_shared<const Factor>(make())};
                                 })
      .second;
}

// (I + lambda D^T D) = L D L^T of the Whittaker smoother, D the (n-2) x n second-difference
// matrix: symmetric, positive definite, five diagonals; L unit lower with sub-diagonals l1, l2.
struct WhittakerFactor {
  std::vector<double> diag, l1, l2;
};

WhittakerFactor FactorWhittaker(size_t n, double lambda) {
  std::vector<double> d0(n), d1(n, 0.0), d2(n, 0.0);  // main, first and second super-diagonal
  for (size_t i = 0; i + 2 < n; ++i) {
    // Row of D: (1, -2, 1) at columns i, i+1, i+2; add lambda * outer product.
    const double c[3] = {1.0, -2.0, 1.0};
    for (size_t a = 0; a < 3; ++a) {
      d0[i + a] += lambda * c[a] * c[a];
      if (a + 1 < 3) d1[i + a] += lambda * c[a] * c[a + 1];
      if (a + 2 < 3) d2[i + a] += lambda * c[a] * c[a + 2];
    }
  }
  for (size_t i = 0; i < n; ++i) d0[i] += 1.0;
  // Banded LDL^T without pivoting.
  WhittakerFactor f{std::vector<double>(n), std::vector<double>(n, 0.0),
                    std::vector<double>(n, 0.0)};
  for (size_t i = 0; i < n; ++i) {
    double v = d0[i];
    if (i >= 1) v -= f.l1[i - 1] * f.l1[i - 1] * f.diag[i - 1];
    if (i >= 2) v -= f.l2[i - 2] * f.l2[i - 2] * f.diag[i - 2];
    f.diag[i] = v;
    if (i + 1 < n) {
      double w = d1[i];
      if (i >= 1) w -= f.l2[i - 1] * f.l1[i - 1] * f.diag[i - 1];
      f.l1[i] = w / f.diag[i];
    }
    if (i + 2 < n) f.l2[i] = d2[i] / f.diag[i];
  }
  return f;
}

// The Thomas algorithm's denominators of the natural spline's system on a uniform grid (rows
// 1 .. n-2, m[0] = m[n-1] = 0) and their inverses: they depend on n only.
struct SplineFactor {
  std::vector<double> denom, inverse;
};

SplineFactor FactorSpline(size_t n) {
  SplineFactor f{std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
  for (size_t i = 1; i + 1 < n; ++i) {
    f.denom[i] = 4.0 - (i > 1 ? f.inverse[i - 1] : 0.0);
    f.inverse[i] = 1.0 / f.denom[i];
  }
  return f;
}

}  // namespace

std::vector<double> WhittakerSmooth(const std::vector<double>& values, double lambda) {
  const size_t n = values.size();
  if (n < 3 || !(lambda > 0)) return values;
  const auto kept =
      Cached<WhittakerFactor>(std::pair{n, lambda}, [&] { return FactorWhittaker(n, lambda); });
  const WhittakerFactor& f = *kept;
  std::vector<double> s(values);
  for (size_t i = 1; i < n; ++i) {
    s[i] -= f.l1[i - 1] * s[i - 1];
    if (i >= 2) s[i] -= f.l2[i - 2] * s[i - 2];
  }
  for (size_t i = 0; i < n; ++i) s[i] /= f.diag[i];
  for (size_t i = n; i-- > 0;) {
    if (i + 1 < n) s[i] -= f.l1[i] * s[i + 1];
    if (i + 2 < n) s[i] -= f.l2[i] * s[i + 2];
  }
  return s;
}

SmoothProfile::SmoothProfile(const Profile& profile, const SmoothingOptions& options) {
  step_ = options.grid_step_m;
  y0_ = profile.y_m.front();
  const double span = profile.y_m.back() - y0_;
  const size_t n = static_cast<size_t>(std::floor(span / step_ + 1e-9)) + 1;
  z_.resize(n);
  size_t k = 0;
  for (size_t i = 0; i < n; ++i) {
    const double y = grid_y(i);
    while (k + 2 < profile.y_m.size() && profile.y_m[k + 1] < y) ++k;
    const double t = (y - profile.y_m[k]) / (profile.y_m[k + 1] - profile.y_m[k]);
    z_[i] = profile.z_m[k] + std::clamp(t, 0.0, 1.0) * (profile.z_m[k + 1] - profile.z_m[k]);
  }
  if (options.cutoff_wavelength_m > 0) {
    const double lambda = std::pow(options.cutoff_wavelength_m / (2 * std::numbers::pi * step_), 4);
    z_ = WhittakerSmooth(z_, lambda);
  }
  // Natural cubic spline on a uniform grid: m[i-1] + 4 m[i] + m[i+1] = 6 (z[i-1] - 2z[i] +
  // z[i+1])/h^2.
  m_.assign(n, 0.0);
  if (n >= 3) {
    // Thomas algorithm on rows 1 .. n-2 (m[0] = m[n-1] = 0).
    const auto kept = Cached<SplineFactor>(n, [n] { return FactorSpline(n); });
    const SplineFactor& f = *kept;
    std::vector<double> dp(n, 0.0);
    for (size_t i = 1; i + 1 < n; ++i) {
      const double r = 6.0 * (z_[i - 1] - 2 * z_[i] + z_[i + 1]) / (step_ * step_);
      dp[i] = (r - (i > 1 ? dp[i - 1] : 0.0)) / f.denom[i];
    }
    for (size_t i = n - 2; i >= 1; --i) {
      m_[i] = dp[i] - f.inverse[i] * m_[i + 1];
      if (i == 1) break;
    }
  }
}

SmoothProfile SmoothedProfile(const Profile& profile, const SmoothingOptions& options) {
  struct Made {
    std::vector<double> y, z;
    double step, cutoff;
    SmoothProfile smooth;
  };
  // A wheelset's wheels and rails, and the wear process's four wheels, each smoothed and
  // resampled only (about 50 kB each).
  return KeptPerThread<Made, 8>(
             [&](const Made& m) {
               return m.step == options.grid_step_m && m.cutoff == options.cutoff_wavelength_m &&
                      m.y == profile.y_m && m.z == profile.z_m;
             },
             [&] {
               return Made{profile.y_m, profile.z_m, options.grid_step_m,
                           options.cutoff_wavelength_m, SmoothProfile(profile, options)};
             })
      .smooth;
}

void SmoothProfile::Locate(double y, size_t* i, double* t) const {
  const double u = (y - y0_) / step_;
  const double last = static_cast<double>(z_.size() - 1);
  const double c = std::clamp(u, 0.0, last);
  size_t k = static_cast<size_t>(c);
  if (k >= z_.size() - 1) k = z_.size() - 2;
  *i = k;
  *t = c - static_cast<double>(k);
}

double SmoothProfile::Z(double y) const {
  size_t i;
  double t;
  Locate(y, &i, &t);
  const double h = step_;
  const double a = 1 - t;
  double z = a * z_[i] + t * z_[i + 1] +
             h * h / 6.0 * ((a * a * a - a) * m_[i] + (t * t * t - t) * m_[i + 1]);
  // Beyond the ends: along the end tangent.
  if (y < y0_) z += (y - y0_) * Slope(y0_);
  if (y > y_max()) z += (y - y_max()) * Slope(y_max());
  return z;
}

double SmoothProfile::Slope(double y) const {
  size_t i;
  double t;
  Locate(y, &i, &t);
  const double h = step_;
  const double a = 1 - t;
  return (z_[i + 1] - z_[i]) / h +
         h / 6.0 * ((1 - 3 * a * a) * m_[i] + (3 * t * t - 1) * m_[i + 1]);
}

double SmoothProfile::SecondDerivative(double y) const {
  size_t i;
  double t;
  Locate(y, &i, &t);
  return (1 - t) * m_[i] + t * m_[i + 1];
}

double SmoothProfile::Curvature(double y) const {
  const double s = Slope(y);
  return SecondDerivative(y) / std::pow(1 + s * s, 1.5);
}

}  // namespace wheelwear::profile
