#include "sim/contact/fastsim.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>
#include <type_traits>

#include "sim/contact/exact_correction.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define WHEELWEAR_FASTSIM_AVX2 1
#include <immintrin.h>
#else
#define WHEELWEAR_FASTSIM_AVX2 0
#endif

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
    double creep_x = 0;  // the strip's own creepage beyond the patch's: none on the ellipse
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
    return {y, a * std::sqrt(q_y), dy, q_y, 0.0};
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
    double creep_x;  // -rolling_rate r_offset: the strip's own creepage beyond the patch's
  };
  GivenStrips(const StripPatch& p, double friction, double rolling_rate)
      : patch(p),
        mu(friction),
        rate(rolling_rate),
        strip_creep(rolling_rate != 0 && p.rolling_radius_offset_m.size() == p.y_m.size()) {}
  Strip At(int j) const {
    const auto k = static_cast<size_t>(j);
    return {patch.y_m[k], patch.half_length_m[k], patch.strip_width_m,
            mu * patch.peak_pressure_pa[k],
            strip_creep ? -rate * patch.rolling_radius_offset_m[k] : 0.0};
  }
  double Bound(const Strip& s, double x) const {
    const double q = 1.0 - x * x / (s.half_length * s.half_length);
    return s.peak * std::sqrt(std::max(0.0, q));
  }
  const StripPatch& patch;
  double mu;
  double rate;
  bool strip_creep;
};
inline bool HasStripCreep(const EllipsePatch&) { return false; }
inline bool HasStripCreep(const GivenStrips& p) { return p.strip_creep; }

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
    int j = 0;
    typename Patch::Strip strip{};
    double dx = 0, area = 0, wx = 0;
    double px = 0, py = 0, strip_work = 0;
    double fx = 0, fy = 0, mz = 0, slip_area = 0, total_area = 0;
  };

  State Start(int j) const {
    State st{j, patch.At(j), 0, 0, 0};
    st.dx = 2.0 * st.strip.half_length / nx;
    st.area = st.dx * st.strip.width;
    st.wx = wx0 - spin * st.strip.y;  // constant along the strip
    if (HasStripCreep(patch)) st.wx += st.strip.creep_x / l1;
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

// What the kernel sums over the strips, in strip order.
struct Sums {
  FastsimTotals totals;
  double work_local = 0, slip_area = 0, total_area = 0;
};

// Every strip, two at a time, added to `sums`.
template <bool kLocal, typename Patch>
void WalkStrips(const Patch& patch, int nx, int ny, double l1, double l2, double wx0, double wy0,
                double spin, FastsimField* field, Sums* sums) {
  using Walk = StripWalk<kLocal, Patch>;
  const Walk walk{patch, nx, l1, l2, wx0, wy0, spin, field};
  auto finish = [&](const typename Walk::State& st) {
    sums->totals.fx_n += st.fx;
    sums->totals.fy_n += st.fy;
    sums->totals.mz_n_m += st.mz;
    if constexpr (kLocal) {
      field->strip_y_m[static_cast<size_t>(st.j)] = st.strip.y;
      field->strip_work_n[static_cast<size_t>(st.j)] = st.strip_work;
      sums->work_local += st.strip_work;
      sums->slip_area += st.slip_area;
      sums->total_area += st.total_area;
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
}

template <bool kLocal>
FastsimTotals Finish(const Sums& sums, FastsimField* field) {
  if constexpr (kLocal) {
    field->work_local_n = sums.work_local;
    field->slip_area_fraction = sums.total_area > 0 ? sums.slip_area / sums.total_area : 0.0;
  }
  return sums.totals;
}

#if WHEELWEAR_FASTSIM_AVX2
// The same kernel on four strips at once (AVX2, chosen at run time): each lane does a scalar
// cell's arithmetic in the same order with the same IEEE operations (no fused multiply-adds:
// only "avx2" is enabled, not "fma"), a slipping lane's Newton steps end where its scalar ones
// would (a lane that has converged is held), and the strips' sums are added in strip order. The
// results are therefore the scalar kernel's to the bit (tests/unit/contact_fastsim_test.cc). A
// last block of fewer than four strips fills its spare lanes with copies of its last strip.
#define WHEELWEAR_AVX2_INLINE [[gnu::always_inline]] inline __attribute__((target("avx2")))

using V = __m256d;

WHEELWEAR_AVX2_INLINE V Set(double x) { return _mm256_set1_pd(x); }
// std::max(a, b) lane by lane: (a < b) ? b : a.
WHEELWEAR_AVX2_INLINE V StdMax(V a, V b) {
  return _mm256_blendv_pd(a, b, _mm256_cmp_pd(a, b, _CMP_LT_OQ));
}
WHEELWEAR_AVX2_INLINE V Select(V mask, V if_true, V if_false) {
  return _mm256_blendv_pd(if_false, if_true, mask);
}
WHEELWEAR_AVX2_INLINE V Abs(V x) { return _mm256_andnot_pd(Set(-0.0), x); }
// The lanes of each vector, to be read one by one.
template <size_t N>
WHEELWEAR_AVX2_INLINE void Spill(const V (&v)[N], double (&out)[N][4]) {
  for (size_t k = 0; k < N; ++k) _mm256_store_pd(out[k], v[k]);
}

// Four strips' geometry and the parameter of their bound (the ellipse's q_y, a given strip's
// peak), lane k strip j + k; past the last strip (a block of fewer than four) the lanes repeat
// it, and their results are dropped.
struct Lanes {
  V y, half_length, width, bound;
  double creep_x[4];  // each strip's own creepage (GivenStrips::Strip::creep_x)
};
inline double BoundParameter(const EllipsePatch::Strip& s) { return s.q_y; }
inline double BoundParameter(const GivenStrips::Strip& s) { return s.peak; }
template <typename Patch>
WHEELWEAR_AVX2_INLINE Lanes LanesOf(const Patch& p, int j, int last) {
  const typename Patch::Strip s0 = p.At(j), s1 = p.At(std::min(j + 1, last)),
                              s2 = p.At(std::min(j + 2, last)), s3 = p.At(std::min(j + 3, last));
  return {_mm256_setr_pd(s0.y, s1.y, s2.y, s3.y),
          _mm256_setr_pd(s0.half_length, s1.half_length, s2.half_length, s3.half_length),
          _mm256_setr_pd(s0.width, s1.width, s2.width, s3.width),
          _mm256_setr_pd(BoundParameter(s0), BoundParameter(s1), BoundParameter(s2),
                         BoundParameter(s3)),
          {s0.creep_x, s1.creep_x, s2.creep_x, s3.creep_x}};
}
// Each patch's Bound, lane by lane.
WHEELWEAR_AVX2_INLINE V BoundOf(const EllipsePatch& p, const Lanes& s, V x) {
  const V q = s.bound - x * x * Set(p.inv_a2);
  return p.parabolic ? Set(p.g_max) * q : Set(p.g_max) * _mm256_sqrt_pd(q);
}
WHEELWEAR_AVX2_INLINE V BoundOf(const GivenStrips& /*p*/, const Lanes& s, V x) {
  const V q = Set(1.0) - x * x / (s.half_length * s.half_length);
  return s.bound * _mm256_sqrt_pd(StdMax(Set(0.0), q));
}

// ProjectOntoBound on the lanes in `slipping` (the others are returned as they came).
WHEELWEAR_AVX2_INLINE void ProjectLanes(double l1, double l2, V g, V slipping, V* tx, V* ty) {
  if (l1 == l2) {
    const V scale = g / _mm256_sqrt_pd(*tx * *tx + *ty * *ty);
    *tx = Select(slipping, *tx * scale, *tx);
    *ty = Select(slipping, *ty * scale, *ty);
    return;
  }
  const V vl1 = Set(l1), vl2 = Set(l2);
  const V l_max = Set(std::max(l1, l2));
  const V ux = vl1 * *tx;
  const V uy = vl2 * *ty;
  const V u2 = ux * ux + uy * uy;
  const V u = _mm256_sqrt_pd(u2);
  const V lower = StdMax(Set(0.0), u / g - l_max);
  V mu = StdMax(lower, u / g - (vl1 * ux * ux + vl2 * uy * uy) / u2);
  V ax = mu + vl1;
  V ay = mu + vl2;
  V r = Set(1.0) / (ax * ay);
  V active = slipping;
  for (int iter = 0; iter < 8 && _mm256_movemask_pd(active) != 0; ++iter) {
    const V ix = ay * r;
    const V iy = ax * r;
    const V px = ux * ix;
    const V py = uy * iy;
    const V p2 = px * px + py * py;
    const V step = p2 * (_mm256_sqrt_pd(p2) - g) / (g * (px * px * ix + py * py * iy));
    const V mu_next = StdMax(lower, mu + step);
    const V ax_next = mu_next + vl1;
    const V ay_next = mu_next + vl2;
    mu = Select(active, mu_next, mu);
    ax = Select(active, ax_next, ax);
    ay = Select(active, ay_next, ay);
    r = Select(active, Set(1.0) / (ax_next * ay_next), r);
    // Converged lanes stop where the scalar loop breaks.
    const V done = _mm256_cmp_pd(Abs(step), Set(1e-5) * (mu_next + l_max), _CMP_LE_OQ);
    active = _mm256_andnot_pd(done, active);
  }
  *tx = Select(slipping, ux * ay * r, *tx);
  *ty = Select(slipping, uy * ax * r, *ty);
}

// The cells' places and areas, which the tractions do not change, strip by strip: x as the
// kernel has it, (hl - (i + 0.5) dx) lane by lane.
WHEELWEAR_AVX2_INLINE void StripGeometry(const Lanes& s, V dx, V area, int j, int lanes, int nx,
                                         FastsimField* field) {
  alignas(32) double g[4][4];
  _mm256_store_pd(g[0], s.half_length);
  _mm256_store_pd(g[1], dx);
  _mm256_store_pd(g[2], s.y);
  _mm256_store_pd(g[3], area);
  for (int lane = 0; lane < lanes; ++lane) {
    const auto k0 = static_cast<size_t>((j + lane) * nx);
    for (int i = 0; i < nx; ++i) {
      const auto k = k0 + static_cast<size_t>(i);
      field->x_m[k] = g[0][lane] - (i + 0.5) * g[1][lane];
      field->y_m[k] = g[2][lane];
      field->area_m2[k] = g[3][lane];
    }
  }
}

// Writes `cells` cells (from cell i0) of strips j.. j + lanes - 1 from the tile: each output's
// rows (cell by cell, lanes across) transposed to each strip's cells.
WHEELWEAR_AVX2_INLINE void FlushTile(const double (&tile)[5][4][4], const int (&slip)[4], int cells,
                                     int i0, int j, int lanes, int nx, FastsimField* field) {
  double* const out[5] = {field->px_pa.data(), field->py_pa.data(), field->slip_x.data(),
                          field->slip_y.data(), field->work_n.data()};
  for (int lane = 0; lane < lanes; ++lane) {
    const auto k = static_cast<size_t>((j + lane) * nx + i0);
    for (int c = 0; c < cells; ++c) {
      field->slipping[k + static_cast<size_t>(c)] =
          static_cast<std::uint8_t>((slip[c] >> lane) & 1);
    }
  }
  if (cells == 4) {
    for (int a = 0; a < 5; ++a) {
      const V r0 = _mm256_load_pd(tile[a][0]), r1 = _mm256_load_pd(tile[a][1]);
      const V r2 = _mm256_load_pd(tile[a][2]), r3 = _mm256_load_pd(tile[a][3]);
      const V t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
      const V t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
      const V col[4] = {_mm256_permute2f128_pd(t0, t2, 0x20), _mm256_permute2f128_pd(t1, t3, 0x20),
                        _mm256_permute2f128_pd(t0, t2, 0x31), _mm256_permute2f128_pd(t1, t3, 0x31)};
      for (int lane = 0; lane < lanes; ++lane) {
        _mm256_storeu_pd(out[a] + (j + lane) * nx + i0, col[lane]);
      }
    }
    return;
  }
  for (int a = 0; a < 5; ++a) {
    for (int lane = 0; lane < lanes; ++lane) {
      for (int c = 0; c < cells; ++c) out[a][(j + lane) * nx + i0 + c] = tile[a][c][lane];
    }
  }
}

template <bool kLocal, typename Patch>
__attribute__((target("avx2"))) FastsimTotals KernelAvx2(const Patch& patch, int nx, int ny,
                                                         double l1, double l2, double wx0,
                                                         double wy0, double spin,
                                                         FastsimField* field) {
  Sums sums;
  const V vl1 = Set(l1), vl2 = Set(l2), vspin = Set(spin), vwy0 = Set(wy0), half = Set(0.5);
  for (int j = 0; j < ny; j += 4) {
    const int lanes = std::min(4, ny - j);
    const Lanes s = LanesOf(patch, j, ny - 1);
    const V dx = Set(2.0) * s.half_length / Set(static_cast<double>(nx));
    const V area = dx * s.width;
    V wx = Set(wx0) - vspin * s.y;
    if (HasStripCreep(patch)) {
      // As the scalar walk: each lane's creepage over l1, added to the rigid slip.
      wx = wx + _mm256_setr_pd(s.creep_x[0] / l1, s.creep_x[1] / l1, s.creep_x[2] / l1,
                               s.creep_x[3] / l1);
    }
    V px = Set(0.0), py = Set(0.0), fx = Set(0.0), fy = Set(0.0), mz = Set(0.0);
    V strip_work = Set(0.0), lane_slip_area = Set(0.0), lane_area = Set(0.0);
    alignas(32) double tile[5][4][4];  // output, cell (i mod 4), lane
    int slip_tile[4] = {0, 0, 0, 0};
    if constexpr (kLocal) StripGeometry(s, dx, area, j, lanes, nx, field);
    for (int i = 0; i < nx; ++i) {
      const V x = s.half_length - Set(i + 0.5) * dx;
      const V h = i == 0 ? half * dx : dx;
      const V wy = vwy0 + vspin * (x + half * h);
      V tx = px - h * wx;
      V ty = py - h * wy;
      const V bound = BoundOf(patch, s, x);
      const V t2 = tx * tx + ty * ty;
      const V slipping = _mm256_cmp_pd(t2, bound * bound, _CMP_GT_OQ);
      const int slip_bits = _mm256_movemask_pd(slipping);
      if (slip_bits != 0) ProjectLanes(l1, l2, bound, slipping, &tx, &ty);
      if constexpr (kLocal) {
        const V sx = Select(slipping, vl1 * (wx - (px - tx) / h), Set(0.0));
        const V sy = Select(slipping, vl2 * (wy - (py - ty) / h), Set(0.0));
        V work = Select(slipping, -(half * (px + tx) * sx + half * (py + ty) * sy) * h * s.width,
                        Set(0.0));
        if (i == nx - 1) work = work + half * (vl1 * tx * tx + vl2 * ty * ty) * s.width;
        // Four cells at a time go out as rows, one vector store per strip and output, after a
        // 4 x 4 transpose. Stored lane by lane instead (nine scalar stores per cell), the kernel
        // ran at 1.4-1.6 x the scalar one's speed against 1.6-1.7 x (bench/contact_bench).
        const int c = i % 4;
        _mm256_store_pd(tile[0][c], tx);
        _mm256_store_pd(tile[1][c], ty);
        _mm256_store_pd(tile[2][c], sx);
        _mm256_store_pd(tile[3][c], sy);
        _mm256_store_pd(tile[4][c], work);
        slip_tile[c] = slip_bits;
        if (c == 3 || i == nx - 1) FlushTile(tile, slip_tile, c + 1, i - c, j, lanes, nx, field);
        strip_work = strip_work + work;
        lane_slip_area = lane_slip_area + Select(slipping, area, Set(0.0));
        lane_area = lane_area + area;
      }
      px = tx;
      py = ty;
      fx = fx + tx * area;
      fy = fy + ty * area;
      mz = mz + (ty * x - tx * s.y) * area;
    }
    alignas(32) double f[7][4];
    Spill({fx, fy, mz, strip_work, lane_slip_area, lane_area, s.y}, f);
    for (int lane = 0; lane < lanes; ++lane) {
      sums.totals.fx_n += f[0][lane];
      sums.totals.fy_n += f[1][lane];
      sums.totals.mz_n_m += f[2][lane];
      if constexpr (kLocal) {
        field->strip_y_m[static_cast<size_t>(j + lane)] = f[6][lane];
        field->strip_work_n[static_cast<size_t>(j + lane)] = f[3][lane];
        sums.work_local += f[3][lane];
        sums.slip_area += f[4][lane];
        sums.total_area += f[5][lane];
      }
    }
  }
  return Finish<kLocal>(sums, field);
}
#undef WHEELWEAR_AVX2_INLINE
#endif  // WHEELWEAR_FASTSIM_AVX2

// The kernel the CPU allows: four strips at a time where it has AVX2 and `vector` asks for it.
template <bool kLocal, typename Patch>
FastsimTotals Kernel(const Patch& patch, int nx, int ny, double l1, double l2, double wx0,
                     double wy0, double spin, FastsimField* field, bool vector) {
#if WHEELWEAR_FASTSIM_AVX2
  if (vector) return KernelAvx2<kLocal>(patch, nx, ny, l1, l2, wx0, wy0, spin, field);
#else
  (void)vector;
#endif
  Sums sums;
  WalkStrips<kLocal>(patch, nx, ny, l1, l2, wx0, wy0, spin, field, &sums);
  return Finish<kLocal>(sums, field);
}

struct Flexibilities {
  KalkerCoefficients c;
  double l1 = 0, l2 = 0, l3 = 0;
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

// FASTSIM on `patch` with the flexibilities of the ellipse (a, b), the creepages and material of
// `in` (a FastsimInput or a StripPatchInput), its global work (4.7), the exact correction where a
// Hertz ellipse's input asks for it (its table is of Hertzian patches) and, with the local
// outputs, K-hat (4.12).
template <bool kLocal, typename Patch, typename Input>
FastsimTotals Run(const Patch& patch, double a, double b, const Input& in, int nx, int ny,
                  bool vector, FastsimField* field) {
  const double xi = in.creep_x, eta = in.creep_y, phi = in.spin_per_m;
  const Flexibilities f = CalcFlexibilities(a, b, in.poisson_ratio, in.shear_modulus_pa);
  FastsimTotals t =
      Kernel<kLocal>(patch, nx, ny, f.l1, f.l2, xi / f.l1, eta / f.l2, phi / f.l3, field, vector);
  t.work_global_n = -(t.fx_n * xi + t.fy_n * eta + t.mz_n_m * phi);
  if constexpr (std::is_same_v<Input, FastsimInput>) {
    if (in.correction == FastsimCorrection::kExact) {
      t = ExactCorrection::For(nx, ny, in.bound).Corrected(t, in, f.c);
    }
  }
  if constexpr (kLocal) {
    field->totals = t;
    field->coefficients = f.c;
    // Not below 0: the exact theory's global work is never negative, an interpolated one
    // could be by a rounding's worth where the creepages vanish.
    field->k_hat =
        field->work_local_n > 0 ? std::max(0.0, t.work_global_n) / field->work_local_n : 1.0;
  }
  return t;
}

template <bool kLocal>
FastsimTotals EllipseKernel(const FastsimInput& in, int nx, int ny, bool vector,
                            FastsimField* field) {
  return Run<kLocal>(EllipsePatch(in, ny), in.a_m, in.b_m, in, nx, ny, vector, field);
}

template <bool kLocal>
FastsimTotals StripKernel(const StripPatchInput& in, int nx, int ny, bool vector,
                          FastsimField* field) {
  const StripPatch& p = *in.patch;
  return Run<kLocal>(GivenStrips(p, in.friction_coefficient, in.rolling_rate_per_m),
                     p.equivalent_a_m, p.equivalent_b_m, in, nx, ny, vector, field);
}

}  // namespace

bool Fastsim::Avx2Available() {
#if WHEELWEAR_FASTSIM_AVX2
  // __builtin_cpu_init first: the first call may come from a static initialiser, before the
  // runtime has read the CPU's features.
  static const bool available = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return available;
#else
  return false;
#endif
}

Fastsim::Fastsim(int nx, int ny, FastsimKernel kernel)
    : nx_(nx), ny_(ny), vector_(kernel != FastsimKernel::kScalar && Avx2Available()) {}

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
  return EllipseKernel<false>(input, nx_, ny_, vector_, nullptr);
}

void Fastsim::CalcField(const FastsimInput& input, FastsimField* field) const {
  assert(field != nullptr && field->nx == nx_ && field->ny == ny_);
  EllipseKernel<true>(input, nx_, ny_, vector_, field);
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
  return StripKernel<false>(input, nx_, ny_, vector_, nullptr);
}

void Fastsim::CalcField(const StripPatchInput& input, FastsimField* field) const {
  assert(field != nullptr && field->nx == nx_ && field->ny == ny_);
  assert(input.patch != nullptr && input.patch->strips() == ny_);
  StripKernel<true>(input, nx_, ny_, vector_, field);
}

}  // namespace wheelwear::contact
