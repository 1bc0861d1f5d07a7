#include "sim/track/route.h"

#include <algorithm>
#include <cmath>

#include "sim/core/constants.h"
#include "sim/core/field_error.h"

namespace wheelwear::track {
namespace {

constexpr double kMinRadiusM = 50.0;
constexpr double kMaxRouteM = 2e6;
constexpr double kMaxCantM = 0.2;
constexpr double kMaxWideningM = 0.035;
constexpr double kIrregularityBlendM = 20.0;

bool Finite(double x) { return std::isfinite(x); }
bool InRunSpeeds(double v) {
  return v >= constants::kMinRunSpeed_m_per_s && v <= constants::kMaxRunSpeed_m_per_s;
}

double Sign(CurveDirection d) {
  return d == CurveDirection::kLeft ? 1.0 : d == CurveDirection::kRight ? -1.0 : 0.0;
}

}  // namespace

std::optional<std::string> ValidateRoute(const RouteSpec& spec) {
  if (spec.segments.empty()) return "segments: a route needs at least one segment";
  if (!Finite(spec.cant_base_m) || spec.cant_base_m < 1.0 || spec.cant_base_m > 2.0) {
    return FieldError("cant_base_m", "must be 1 to 2 m", spec.cant_base_m);
  }
  if (!Finite(spec.acceleration_m_per_s2) || spec.acceleration_m_per_s2 <= 0 ||
      spec.acceleration_m_per_s2 > 5) {
    return FieldError("acceleration_m_per_s2", "must be above 0 and at most 5 m/s^2",
                      spec.acceleration_m_per_s2);
  }
  if (!InRunSpeeds(spec.speed_m_per_s)) {
    return FieldError("speed_m_per_s", "must be 1 to 100 m/s", spec.speed_m_per_s);
  }
  for (auto [value, name] : {std::pair{spec.tread_friction, "tread_friction"},
                             std::pair{spec.flange_friction, "flange_friction"}}) {
    if (!Finite(value) || value <= 0 || value > 1) {
      return FieldError(name, "must be above 0 and at most 1", value);
    }
  }
  double total = 0;
  for (size_t i = 0; i < spec.segments.size(); ++i) {
    const RouteSegment& s = spec.segments[i];
    const std::string at = "segments[" + std::to_string(i) + "].";
    if (!Finite(s.length_m) || s.length_m <= 0) {
      return FieldError(at + "length_m", "must be above 0", s.length_m);
    }
    total += s.length_m;
    if (!Finite(s.radius_m) || s.radius_m < 0 || (s.radius_m > 0 && s.radius_m < kMinRadiusM) ||
        s.radius_m > 1e6) {
      return FieldError(at + "radius_m", "must be 0 (tangent) or 50 m to 1e6 m", s.radius_m);
    }
    if (s.radius_m > 0 && s.direction == CurveDirection::kTangent) {
      return at + "direction: a curve turns left or right";
    }
    if (s.radius_m == 0 && s.direction != CurveDirection::kTangent) {
      return at + "direction: tangent track (radius_m 0) turns neither way";
    }
    if (!Finite(s.cant_m) || s.cant_m < 0 || s.cant_m > kMaxCantM) {
      return FieldError(at + "cant_m", "must be 0 to 0.2 m", s.cant_m);
    }
    if (s.radius_m == 0 && s.cant_m > 0) {
      return FieldError(at + "cant_m", "tangent track has no outer rail to raise", s.cant_m);
    }
    if (!Finite(s.gauge_widening_m) || s.gauge_widening_m < 0 ||
        s.gauge_widening_m > kMaxWideningM) {
      return FieldError(at + "gauge_widening_m", "must be 0 to 0.035 m", s.gauge_widening_m);
    }
    if (!Finite(s.transition_m) || s.transition_m < 0 || s.transition_m > s.length_m) {
      return FieldError(at + "transition_m", "must be 0 to the segment's length_m", s.transition_m);
    }
    if (s.speed_m_per_s != 0 && !InRunSpeeds(s.speed_m_per_s)) {
      return FieldError(at + "speed_m_per_s", "must be 0 (the default) or 1 to 100 m/s",
                        s.speed_m_per_s);
    }
    for (auto [value, name] : {std::pair{s.tread_friction, "tread_friction"},
                               std::pair{s.flange_friction, "flange_friction"}}) {
      if (!Finite(value) || value < 0 || value > 1) {
        return FieldError(at + name, "must be 0 (the default) or up to 1", value);
      }
    }
    if (s.fra_class != 0 && ScaleFactorM(s.fra_class) == 0) {
      return FieldError(at + "fra_class", "must be 4, 5 or 6 (0: the case's)", s.fra_class);
    }
    if (!Finite(s.amplitude_multiplier) || s.amplitude_multiplier > 10) {
      return FieldError(at + "amplitude_multiplier", "must be at most 10", s.amplitude_multiplier);
    }
  }
  if (total > kMaxRouteM) return FieldError("segments", "total length_m at most 2e6 m", total);
  return std::nullopt;
}

RouteSpec TangentRoute(double length_m, double speed_m_per_s, double friction) {
  RouteSpec spec;
  spec.segments.push_back(RouteSegment{.length_m = length_m});
  spec.speed_m_per_s = speed_m_per_s;
  spec.tread_friction = spec.flange_friction = friction;
  return spec;
}

Route::Route(const RouteSpec& spec) : spec_(spec) {
  double end = 0, curvature = 0, cant = 0, widening = 0, heading = 0;
  for (const RouteSegment& s : spec_.segments) {
    const double sign = Sign(s.direction);
    // Cant as the right rail's height over the left: a left curve raises the right one.
    const Shape shape{curvature, s.radius_m > 0 ? sign / s.radius_m : 0.0,
                      cant,      sign * s.cant_m,
                      widening,  s.gauge_widening_m};
    heading_start_.push_back(heading);
    heading += 0.5 * (shape.curvature_from + shape.curvature_to) * s.transition_m +
               shape.curvature_to * (s.length_m - s.transition_m);
    end += s.length_m;
    ends_.push_back(end);
    shapes_.push_back(shape);
    curvature = shape.curvature_to;
    cant = shape.cant_to;
    widening = shape.widening_to;
  }
  heading_start_.push_back(heading);

  // The speed profile: each grid point at most the speed of the segments it touches, reached
  // and left at the route's acceleration (a forward and a backward pass), the times from
  // constant acceleration between grid points.
  const double length = length_m();
  const size_t n = static_cast<size_t>(std::ceil(length / step_m_)) + 1;
  step_m_ = length / static_cast<double>(n - 1);
  speed_.resize(n);
  for (size_t k = 0; k < n; ++k) {
    const double s = step_m_ * static_cast<double>(k);
    const int i = std::max(0, SegmentAt(s));
    double v = segment(i).speed_m_per_s > 0 ? segment(i).speed_m_per_s : spec_.speed_m_per_s;
    if (i > 0 && s - segment_start_m(i) < 1e-9 * length) {  // a boundary: the slower one
      const double before = segment(i - 1).speed_m_per_s;
      v = std::min(v, before > 0 ? before : spec_.speed_m_per_s);
    }
    speed_[k] = v;
  }
  const double two_a_ds = 2 * spec_.acceleration_m_per_s2 * step_m_;
  for (size_t k = 1; k < n; ++k) {
    speed_[k] = std::min(speed_[k], std::sqrt(speed_[k - 1] * speed_[k - 1] + two_a_ds));
  }
  for (size_t k = n - 1; k-- > 0;) {
    speed_[k] = std::min(speed_[k], std::sqrt(speed_[k + 1] * speed_[k + 1] + two_a_ds));
  }
  time_.assign(n, 0.0);
  for (size_t k = 1; k < n; ++k) {
    time_[k] = time_[k - 1] + 2 * step_m_ / (speed_[k - 1] + speed_[k]);
  }
}

int Route::SegmentAt(double s_m) const {
  if (s_m < 0) return -1;
  const auto it = std::upper_bound(ends_.begin(), ends_.end(), s_m);
  return static_cast<int>(
      std::min<ptrdiff_t>(it - ends_.begin(), static_cast<ptrdiff_t>(ends_.size()) - 1));
}

double Route::Blend(double s_m, double Shape::*from, double Shape::*to) const {
  const int i = SegmentAt(s_m);
  if (i < 0) return 0.0;
  const Shape& shape = shapes_[static_cast<size_t>(i)];
  const double u = s_m - segment_start_m(i);
  const double t = segment(i).transition_m;
  if (u >= t) return shape.*to;
  return shape.*from + (shape.*to - shape.*from) * u / t;
}

double Route::CurvaturePerM(double s_m) const {
  return Blend(s_m, &Shape::curvature_from, &Shape::curvature_to);
}

double Route::CantM(double s_m) const { return Blend(s_m, &Shape::cant_from, &Shape::cant_to); }

double Route::CantRollRad(double s_m) const { return RollOfCantRad(CantM(s_m)); }

double Route::RollOfCantRad(double cant_m) const { return -std::asin(cant_m / spec_.cant_base_m); }

double Route::GaugeWideningM(double s_m) const {
  return Blend(s_m, &Shape::widening_from, &Shape::widening_to);
}

std::vector<double> Route::GaugeWideningsM() const {
  std::vector<double> w = {0.0};
  for (const RouteSegment& s : spec_.segments) w.push_back(s.gauge_widening_m);
  std::sort(w.begin(), w.end());
  w.erase(std::unique(w.begin(), w.end()), w.end());
  return w;
}

double Route::HeadingRad(double s_m) const {
  const int i = SegmentAt(s_m);
  if (i < 0) return 0.0;
  const Shape& shape = shapes_[static_cast<size_t>(i)];
  const double u = s_m - segment_start_m(i);
  const double t = segment(i).transition_m;
  const double base = heading_start_[static_cast<size_t>(i)];
  if (u < t) {
    return base + shape.curvature_from * u +
           (shape.curvature_to - shape.curvature_from) * u * u / (2 * t);
  }
  return base + 0.5 * (shape.curvature_from + shape.curvature_to) * t +
         shape.curvature_to * (u - t);
}

bool Route::has_own_irregularity() const {
  for (const RouteSegment& s : spec_.segments) {
    if (s.fra_class != 0 || s.amplitude_multiplier >= 0) return true;
  }
  return false;
}

double Route::IrregularityFactor(double s_m, int base_class, double base_multiplier,
                                 AlignmentScale scale) const {
  auto factor = [&](int i) {
    const RouteSegment& g = segment(i);
    const int cls = g.fra_class != 0 ? g.fra_class : base_class;
    const double m = g.amplitude_multiplier >= 0 ? g.amplitude_multiplier : base_multiplier;
    return m * std::sqrt(ScaleFactorM(cls, scale) / ScaleFactorM(base_class, scale));
  };
  const int i = std::max(0, SegmentAt(s_m));
  const double here = factor(i);
  const double u = s_m - segment_start_m(i);
  const double blend = std::min(kIrregularityBlendM, segment(i).length_m);
  if (i == 0 || u >= blend) return here;
  const double before = factor(i - 1);
  return before + (here - before) * u / blend;
}

double Route::TreadFriction(double s_m) const {
  const double mu = segment(std::max(0, SegmentAt(s_m))).tread_friction;
  return mu > 0 ? mu : spec_.tread_friction;
}

double Route::FlangeFriction(double s_m) const {
  const double mu = segment(std::max(0, SegmentAt(s_m))).flange_friction;
  return mu > 0 ? mu : spec_.flange_friction;
}

double Route::SpeedAt(double s_m) const {
  if (s_m <= 0) return speed_.front();
  if (s_m >= length_m()) return speed_.back();
  const double x = s_m / step_m_;
  const size_t k = std::min(static_cast<size_t>(x), speed_.size() - 2);
  // v^2 is linear in s at constant acceleration.
  const double v0 = speed_[k] * speed_[k], v1 = speed_[k + 1] * speed_[k + 1];
  return std::sqrt(v0 + (v1 - v0) * (x - static_cast<double>(k)));
}

Route::Motion Route::MotionAt(double t_s) const {
  if (t_s <= 0) return {speed_.front() * t_s, speed_.front(), 0.0};
  if (t_s >= time_.back()) {
    return {length_m() + speed_.back() * (t_s - time_.back()), speed_.back(), 0.0};
  }
  const size_t k =
      static_cast<size_t>(std::upper_bound(time_.begin(), time_.end(), t_s) - time_.begin()) - 1;
  const double v0 = speed_[k], v1 = speed_[k + 1];
  const double accel = (v1 * v1 - v0 * v0) / (2 * step_m_);
  const double tau = t_s - time_[k];
  return {step_m_ * static_cast<double>(k) + v0 * tau + 0.5 * accel * tau * tau, v0 + accel * tau,
          accel};
}

}  // namespace wheelwear::track
