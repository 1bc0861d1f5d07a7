#include "sim/wear/wear_laws.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sim/core/units.h"

namespace wheelwear::wear {

std::string_view WearLawName(WearLawKind kind) {
  switch (kind) {
    case WearLawKind::kWork:
      return "work";
    case WearLawKind::kArchard:
      return "archard";
    case WearLawKind::kUsfd:
      return "usfd";
  }
  return "work";
}

double VolumePerJoule(const WearLaw& law) {
  if (law.scale_factor > 0) {
    // in^3 per ft-lb, to m^3 per J.
    return law.scale_factor * units::kCubicMetrePerCubicInch / units::PoundFeetToNewtonMetres(1.0);
  }
  return law.wear_index_m2_per_n * law.distance_amplification;
}

double ArchardCoefficient(const ArchardMap& map, double pressure_pa, double sliding_m_per_s,
                          double friction_coefficient) {
  double k = map.k_mild_fast;
  if (pressure_pa > map.seizure_pressure_ratio * map.hardness_pa) {
    k = map.k_seizure;
  } else if (sliding_m_per_s < map.mild_velocity_m_per_s) {
    k = map.k_mild_slow;
  } else if (sliding_m_per_s <= map.severe_velocity_m_per_s) {
    k = map.k_severe;
  }
  return friction_coefficient < map.lubricated_below ? k * map.lubricated_factor : k;
}

double UsfdRate(const UsfdLaw& law, double t_gamma) {
  if (!(t_gamma > 0)) return 0.0;
  if (t_gamma < law.mild_limit_n_per_mm2) return law.mild_slope * t_gamma;
  if (t_gamma <= law.severe_limit_n_per_mm2) return law.severe_rate;
  return law.catastrophic_slope * t_gamma - law.catastrophic_offset;
}

void PatchPressure(const contact::FastsimInput& in, const contact::FastsimField& f,
                   std::vector<double>* pressure) {
  const bool parabolic = in.bound == contact::TractionBound::kParabolic;
  const size_t n = f.x_m.size();
  pressure->resize(n);
  double carried = 0;
  // Reciprocals once: a division per cell was most of this loop's time.
  const double inv_a = 1.0 / in.a_m;
  const double inv_b = 1.0 / in.b_m;
  for (size_t k = 0; k < n; ++k) {
    const double xa = f.x_m[k] * inv_a;
    const double yb = f.y_m[k] * inv_b;
    const double q = 1.0 - xa * xa - yb * yb;
    (*pressure)[k] = q > 0 ? (parabolic ? q : std::sqrt(q)) : 0.0;
    carried += (*pressure)[k] * f.area_m2[k];
  }
  const double scale = carried > 0 ? in.normal_force_n / carried : 0.0;
  for (double& p : *pressure) p *= scale;
}

void StripVolumeRates(const WearLaw& law, const contact::FastsimInput& in,
                      const contact::FastsimField& f, const std::vector<double>& pressure,
                      double speed_m_per_s, StripRates* rates,
                      const std::vector<double>* contact_pressure_pa) {
  const auto ny = static_cast<size_t>(f.ny);
  const auto nx = static_cast<size_t>(f.nx);
  for (auto& r : *rates) r.assign(ny, 0.0);
  const double per_joule = VolumePerJoule(law);
  const double amplification = law.distance_amplification;
  // ug per (m mm^2) times mm^2 is ug per metre rolled; to m^3 through the density.
  const double m3_per_ug = 1e-9 / law.usfd.density_kg_per_m3;
  // The map's regions are read at the contact pressure, Hertz's, whatever pressure the traction
  // bound assumes (the parabolic one peaks 4/3 higher and would reach seizure too soon).
  const double hertz_peak = 3 * in.normal_force_n / (2 * std::numbers::pi * in.a_m * in.b_m);
  const double inv_a = 1.0 / in.a_m;
  const double inv_b = 1.0 / in.b_m;
  const double inv_hardness = 1.0 / law.archard.hardness_pa;
  for (size_t j = 0; j < ny; ++j) {
    // (4.18): the strips carry K-hat, so that they add up to the global work (4.7).
    (*rates)[0][j] = per_joule * f.k_hat * f.strip_work_n[j];
    double archard = 0;
    double usfd = 0;
    for (size_t i = 0; i < nx; ++i) {
      const size_t k = j * nx + i;
      const double area = f.area_m2[k];
      const double sx = f.slip_x[k];
      const double sy = f.slip_y[k];
      // Adhering cells without work (most of a tread patch) wear under neither law.
      if (!(area > 0) || (sx == 0 && sy == 0 && !(f.work_n[k] > 0))) continue;
      // Sliding distance per distance rolled: FASTSIM's slip is the slip velocity over V (small
      // numbers: no overflow for hypot to guard against).
      const double slip = std::sqrt(sx * sx + sy * sy);
      if (slip > 0) {
        const double xa = f.x_m[k] * inv_a;
        const double yb = f.y_m[k] * inv_b;
        const double contact_pressure =
            contact_pressure_pa != nullptr
                ? (*contact_pressure_pa)[k]
                : hertz_peak * std::sqrt(std::max(0.0, 1 - xa * xa - yb * yb));
        const double k_a = ArchardCoefficient(law.archard, contact_pressure, slip * speed_m_per_s,
                                              in.friction_coefficient);
        archard += k_a * pressure[k] * slip * area * inv_hardness;
      }
      // T gamma / A locally: the cell's frictional work per distance rolled over its area.
      const double t_gamma_n_per_mm2 = f.work_n[k] / area * 1e-6;
      usfd += UsfdRate(law.usfd, t_gamma_n_per_mm2) * (area * 1e6) * m3_per_ug;
    }
    (*rates)[1][j] = amplification * archard;
    (*rates)[2][j] = amplification * usfd;
  }
}

}  // namespace wheelwear::wear
