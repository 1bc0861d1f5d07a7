#include "sim/contact/fastsim.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

namespace wheelwear::contact {
namespace {

constexpr double kPi = std::numbers::pi;

// Projects a trial traction t (beyond the bound g) onto |p| = g such that p opposes the slip
// s = D (w - dp/h) it leaves, D = diag(l1, l2): p = (mu I + D)^-1 D t for the mu > 0 that puts p on
// the bound. With l1 = l2 this is Kalker's rule p = g t/|t|; with l1 != l2 it keeps Coulomb's
// law exact (the slip is then -mu/h p). The root is bracketed in
// [|u|/g - max(l), |u|/g - min(l)], u = D t.
//
// Newton on 1/|p(mu)| - 1/g, which is linear in mu when l1 = l2 (|p| = |u| / (mu + l)) and
// nearly so for the flexibilities' ratios Kalker's coefficients give (0.75-1.3): it converges in
// fewer steps than Newton on |p|^2 - g^2 (1.6 against 2.2 on average). It stops once a step is
// below 1e-5 of mu + max(l), which leaves mu within about 1.5e-12 of that (quadratic
// convergence, a small constant: checked against bisection over 20,000 trials). One reciprocal
// per step serves both 1/(mu + l1) and 1/(mu + l2).
[[gnu::always_inline]] inline void ProjectOntoBound(double l1, double l2, double g, double* tx,
                                                    double* ty) {
  if (l1 == l2) {  // Kalker's radial rule, exactly
    const double scale = g / std::sqrt(*tx * *tx + *ty * *ty);
    *tx *= scale;
    *ty *= scale;
    return;
  }
  const double ux = l1 * *tx;
  const double uy = l2 * *ty;
  const double l_max = std::max(l1, l2);
  const double u2 = ux * ux + uy * uy;
  const double u = std::sqrt(u2);
  // The root lies in [u/g - l_max, u/g - l_min]; start from the flexibility weighted by the
  // direction of the trial, exact for a trial along x or y, and never leave the left end.
  const double lower = std::max(0.0, u / g - l_max);
  double mu = std::max(lower, u / g - (l1 * ux * ux + l2 * uy * uy) / u2);
  double ax = mu + l1;
  double ay = mu + l2;
  double r = 1.0 / (ax * ay);
  for (int iter = 0; iter < 8; ++iter) {
    const double ix = ay * r;  // 1 / (mu + l1)
    const double iy = ax * r;  // 1 / (mu + l2)
    const double px = ux * ix;
    const double py = uy * iy;
    const double p2 = px * px + py * py;
    // d(1/|p|)/dmu = (px^2/(mu+l1) + py^2/(mu+l2)) / |p|^3.
    const double step = p2 * (std::sqrt(p2) - g) / (g * (px * px * ix + py * py * iy));
    mu = std::max(lower, mu + step);
    ax = mu + l1;
    ay = mu + l2;
    r = 1.0 / (ax * ay);
    if (std::abs(step) <= 1e-5 * (mu + l_max)) break;
  }
  *tx = ux * ay * r;
  *ty = uy * ax * r;
}

// The Hertz ellipse, strip by strip: strips of equal width across |y| < b, each as long as the
// ellipse there, with Kalker's bound (parabolic or elliptic).
struct EllipsePatch {
  struct Strip {
    double y, half_length, width, q_y;
  };
  EllipsePatch(const FastsimInput& in, int ny)
      : a(in.a_m),
        b(in.b_m),
        dy(2.0 * in.b_m / ny),
        parabolic(in.bound == TractionBound::kParabolic),
        g_max(in.friction_coefficient * (parabolic
                                             ? 2.0 * in.normal_force_n / (kPi * a * b)
                                             : 3.0 * in.normal_force_n / (2.0 * kPi * a * b))),
        inv_a2(1.0 / (a * a)),
        inv_b2(1.0 / (b * b)) {}
  Strip At(int j) const {
    const double y = -b + (j + 0.5) * dy;
    const double q_y = 1.0 - y * y * inv_b2;
    return {y, a * std::sqrt(q_y), dy, q_y};
  }
  double Bound(const Strip& s, double x) const {
    const double q = s.q_y - x * x * inv_a2;
    return parabolic ? g_max * q : g_max * std::sqrt(q);
  }
  double a, b, dy;
  bool parabolic;
  double g_max, inv_a2, inv_b2;
};

// A patch of any shape given strip by strip (StripPatch), the bound semi-elliptic along x.
struct GivenStrips {
  struct Strip {
    double y, half_length, width, peak;
  };
  GivenStrips(const StripPatch& p, double friction) : patch(p), mu(friction) {}
  Strip At(int j) const {
    const auto k = static_cast<size_t>(j);
    return {patch.y_m[k], patch.half_length_m[k], patch.strip_width_m,
            mu * patch.peak_pressure_pa[k]};
  }
  double Bound(const Strip& s, double x) const {
    const double q = 1.0 - x * x / (s.half_length * s.half_length);
    return s.peak * std::sqrt(std::max(0.0, q));
  }
  const StripPatch& patch;
  double mu;
};

// One kernel for every patch and both variants: kLocal adds the per-cell outputs. The patch gives
// each strip's place, length and width, and the traction bound; the rigid slip over the
// flexibilities is (wx0 - spin y, wy0 + spin x), wx0 = xi/L1, wy0 = eta/L2, spin = phi/L3.
//
// Each strip is a chain of cells, each depending on the one before it through the traction, and
// a slipping cell's projection is a chain of divisions and square roots: one strip at a time the
// processor waits on their latency. The strips are independent, so two advance together, cell by
// cell, and their chains overlap. Each cell's arithmetic is the same either way; only the order
// in which the cells' forces are summed differs (strip by strip, two strips interleaved).
template <bool kLocal, typename Patch>
struct StripWalk {
  const Patch& patch;
  int nx;
  double l1, l2, wx0, wy0, spin;
  FastsimField* field;

  struct State {
    int j;
    typename Patch::Strip strip;
    double dx, area, wx;
    double px = 0, py = 0, strip_work = 0;
    double fx = 0, fy = 0, mz = 0, slip_area = 0, total_area = 0;
  };

  State Start(int j) const {
    State st{j, patch.At(j), 0, 0, 0};
    st.dx = 2.0 * st.strip.half_length / nx;
    st.area = st.dx * st.strip.width;
    st.wx = wx0 - spin * st.strip.y;  // constant along the strip
    return st;
  }

  [[gnu::always_inline]] void Cell(State& st, int i) const {
    const double y = st.strip.y;
    const double dx = st.dx;
    const double x = st.strip.half_length - (i + 0.5) * dx;
    // From the leading edge to the first centre is half a cell, then a cell per step.
    const double h = i == 0 ? 0.5 * dx : dx;
    const double wx = st.wx;
    const double wy = wy0 + spin * (x + 0.5 * h);
    double tx = st.px - h * wx;
    double ty = st.py - h * wy;
    const double bound = patch.Bound(st.strip, x);
    const double t2 = tx * tx + ty * ty;
    const bool slipping = t2 > bound * bound;
    if (slipping) ProjectOntoBound(l1, l2, bound, &tx, &ty);
    if constexpr (kLocal) {
      const double dy = st.strip.width;
      const auto k = static_cast<size_t>(st.j * nx + i);
      double sx = 0;
      double sy = 0;
      double work = 0;
      if (slipping) {
        sx = l1 * (wx - (st.px - tx) / h);
        sy = l2 * (wy - (st.py - ty) / h);
        // The mean traction over the step makes the discrete energy balance telescope, so that
        // the local work adds up to the global one (4.11) up to the quadrature of the bound.
        work = -(0.5 * (st.px + tx) * sx + 0.5 * (st.py + ty) * sy) * h * dy;
      }
      if (i == nx - 1) {
        // Behind the last centre the bound falls to zero at the trailing edge: the elastic
        // energy still stored, (L1 px^2 + L2 py^2)/2 per unit area, is released by slip there.
        work += 0.5 * (l1 * tx * tx + l2 * ty * ty) * dy;
      }
      field->x_m[k] = x;
      field->y_m[k] = y;
      field->area_m2[k] = st.area;
      field->px_pa[k] = tx;
      field->py_pa[k] = ty;
      field->slip_x[k] = sx;
      field->slip_y[k] = sy;
      field->slipping[k] = slipping ? 1 : 0;
      field->work_n[k] = work;
      st.strip_work += work;
      if (slipping) st.slip_area += st.area;
      st.total_area += st.area;
    }
    st.px = tx;
    st.py = ty;
    st.fx += tx * st.area;
    st.fy += ty * st.area;
    st.mz += (ty * x - tx * y) * st.area;  // (2.12)
  }
};

template <bool kLocal, typename Patch>
FastsimTotals Kernel(const Patch& patch, int nx, int ny, double l1, double l2, double wx0,
                     double wy0, double spin, FastsimField* field) {
  using Walk = StripWalk<kLocal, Patch>;
  const Walk walk{patch, nx, l1, l2, wx0, wy0, spin, field};
  FastsimTotals totals;
  double work_local = 0;
  double slip_area = 0;
  double total_area = 0;
  auto finish = [&](const typename Walk::State& st) {
    totals.fx_n += st.fx;
    totals.fy_n += st.fy;
    totals.mz_n_m += st.mz;
    if constexpr (kLocal) {
      field->strip_y_m[static_cast<size_t>(st.j)] = st.strip.y;
      field->strip_work_n[static_cast<size_t>(st.j)] = st.strip_work;
      work_local += st.strip_work;
      slip_area += st.slip_area;
      total_area += st.total_area;
    }
  };
  int j = 0;
  for (; j + 1 < ny; j += 2) {
    typename Walk::State a = walk.Start(j);
    typename Walk::State b = walk.Start(j + 1);
    for (int i = 0; i < nx; ++i) {
      walk.Cell(a, i);
      walk.Cell(b, i);
    }
    finish(a);
    finish(b);
  }
  if (j < ny) {
    typename Walk::State a = walk.Start(j);
    for (int i = 0; i < nx; ++i) walk.Cell(a, i);
    finish(a);
  }
  if constexpr (kLocal) {
    field->work_local_n = work_local;
    field->slip_area_fraction = total_area > 0 ? slip_area / total_area : 0.0;
  }
  return totals;
}

struct Flexibilities {
  KalkerCoefficients c;
  double l1, l2, l3;
};

// (2.32)-(2.34) for an ellipse of semi-axes a (rolling) and b.
Flexibilities CalcFlexibilities(double a, double b, double poisson, double g_mod) {
  Flexibilities f;
  f.c = CalcKalkerCoefficients(a / b, poisson);
  f.l1 = 8.0 * a / (3.0 * f.c.c11 * g_mod);                     // (2.32)
  f.l2 = 8.0 * a / (3.0 * f.c.c22 * g_mod);                     // (2.33)
  f.l3 = kPi * a * std::sqrt(a / b) / (4.0 * f.c.c23 * g_mod);  // (2.34)
  return f;
}

// FASTSIM on `patch` with the flexibilities of the ellipse (a, b), its global work (4.7) and, with
// the local outputs, K-hat (4.12).
template <bool kLocal, typename Patch>
FastsimTotals Run(const Patch& patch, double a, double b, double xi, double eta, double phi,
                  double shear_modulus_pa, double poisson, int nx, int ny, FastsimField* field) {
  const Flexibilities f = CalcFlexibilities(a, b, poisson, shear_modulus_pa);
  FastsimTotals t =
      Kernel<kLocal>(patch, nx, ny, f.l1, f.l2, xi / f.l1, eta / f.l2, phi / f.l3, field);
  t.work_global_n = -(t.fx_n * xi + t.fy_n * eta + t.mz_n_m * phi);
  if constexpr (kLocal) {
    field->totals = t;
    field->coefficients = f.c;
    field->k_hat = field->work_local_n > 0 ? t.work_global_n / field->work_local_n : 1.0;
  }
  return t;
}

template <bool kLocal>
FastsimTotals EllipseKernel(const FastsimInput& in, int nx, int ny, FastsimField* field) {
  return Run<kLocal>(EllipsePatch(in, ny), in.a_m, in.b_m, in.creep_x, in.creep_y, in.spin_per_m,
                     in.shear_modulus_pa, in.poisson_ratio, nx, ny, field);
}

template <bool kLocal>
FastsimTotals StripKernel(const StripPatchInput& in, int nx, int ny, FastsimField* field) {
  const StripPatch& p = *in.patch;
  return Run<kLocal>(GivenStrips(p, in.friction_coefficient), p.equivalent_a_m, p.equivalent_b_m,
                     in.creep_x, in.creep_y, in.spin_per_m, in.shear_modulus_pa, in.poisson_ratio,
                     nx, ny, field);
}

}  // namespace

FastsimField::FastsimField(int cells_x, int strips_y)
    : nx(cells_x),
      ny(strips_y),
      x_m(static_cast<size_t>(nx * ny)),
      y_m(x_m.size()),
      area_m2(x_m.size()),
      px_pa(x_m.size()),
      py_pa(x_m.size()),
      slip_x(x_m.size()),
      slip_y(x_m.size()),
      slipping(x_m.size()),
      work_n(x_m.size()),
      strip_y_m(static_cast<size_t>(ny)),
      strip_work_n(static_cast<size_t>(ny)) {}

FastsimTotals Fastsim::CalcTotals(const FastsimInput& input) const {
  return EllipseKernel<false>(input, nx_, ny_, nullptr);
}

void Fastsim::CalcField(const FastsimInput& input, FastsimField* field) const {
  assert(field != nullptr && field->nx == nx_ && field->ny == ny_);
  EllipseKernel<true>(input, nx_, ny_, field);
}

StripPatchInput OnPatch(const FastsimInput& in, const StripPatch& patch) {
  StripPatchInput s;
  s.patch = &patch;
  s.friction_coefficient = in.friction_coefficient;
  s.creep_x = in.creep_x;
  s.creep_y = in.creep_y;
  s.spin_per_m = in.spin_per_m;
  s.shear_modulus_pa = in.shear_modulus_pa;
  s.poisson_ratio = in.poisson_ratio;
  return s;
}

FastsimTotals Fastsim::CalcTotals(const StripPatchInput& input) const {
  assert(input.patch != nullptr && input.patch->strips() == ny_);
  return StripKernel<false>(input, nx_, ny_, nullptr);
}

void Fastsim::CalcField(const StripPatchInput& input, FastsimField* field) const {
  assert(field != nullptr && field->nx == nx_ && field->ny == ny_);
  assert(input.patch != nullptr && input.patch->strips() == ny_);
  StripKernel<true>(input, nx_, ny_, field);
}

}  // namespace wheelwear::contact
