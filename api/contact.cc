#include "api/contact.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "sim/contact/evaluate.h"
#include "sim/contact/exact_rolling.h"
#include "sim/core/field_error.h"
#include "sim/geometry/wheelset_geometry.h"

namespace wheelwear::api {
namespace {

namespace v1 = wheelwear::v1;

// The exact theory's solves grow as the square of the grid: at most this many elements in the
// finer of its two grids (about 10 s on one core here).
constexpr int kMaxExactCells = 20000;

// The request as the physics' contact case; empty on success, else "field: reason".
std::optional<std::string> ToContactCase(const v1::EvaluateContactRequest& request,
                                         contact::ContactCase* out) {
  contact::ContactCase c;
  c.normal_force_n = request.normal_force_n();
  if (request.has_friction_coefficient()) c.friction_coefficient = request.friction_coefficient();
  c.creep_x = request.creep_x();
  c.creep_y = request.creep_y();
  c.spin_per_m = request.spin_per_m();
  if (request.has_shear_modulus_pa()) c.shear_modulus_pa = request.shear_modulus_pa();
  if (request.has_poisson_ratio()) c.poisson_ratio = request.poisson_ratio();
  // Grids beyond the limit are refused by validation, not wrapped by the conversion to int.
  constexpr uint32_t kLimit = contact::kMaxGridCells + 1;
  if (request.grid_nx() != 0) c.grid_nx = static_cast<int>(std::min(request.grid_nx(), kLimit));
  if (request.grid_ny() != 0) c.grid_ny = static_cast<int>(std::min(request.grid_ny(), kLimit));
  c.bound = request.bound() == v1::TRACTION_BOUND_ELLIPTIC ? contact::TractionBound::kElliptic
                                                           : contact::TractionBound::kParabolic;
  if (auto error =
          ToFastsimCorrection(request.creep_force_model(), "creep_force_model", &c.correction)) {
    return error;
  }
  // A zero in the patch is an unset field (proto3), so that validation names the one missing.
  auto given = [](double v) { return v != 0 ? std::optional(v) : std::nullopt; };
  if (request.has_ellipse()) {
    c.a_m = given(request.ellipse().a_m());
    c.b_m = given(request.ellipse().b_m());
  } else if (request.has_hertz()) {
    c.rolling_radius_m = given(request.hertz().rolling_radius_m());
    c.wheel_transverse_radius_m = given(request.hertz().wheel_transverse_radius_m());
    c.rail_transverse_radius_m = given(request.hertz().rail_transverse_radius_m());
    c.contact_angle_rad = request.hertz().contact_angle_rad();
  }
  if (auto error = contact::ValidateContactCase(c)) return error;
  const uint32_t across = request.exact_elements_across();
  if (across == 1 || across > 100) {
    return FieldError("exact_elements_across", "must be 0 or 2-100 elements", across);
  }
  *out = c;
  return std::nullopt;
}

// Kalker's exact theory on the evaluation's ellipse, beside FASTSIM's totals.
Status SolveExact(const contact::ContactCase& c, const contact::ContactEvaluation& e,
                  const contact::FastsimTotals& fastsim, int across, v1::ExactRolling* out) {
  const contact::ExactRollingGrid grid = contact::SquareGrid(e.a_m, e.b_m, across);
  if (4.0 * grid.nx * grid.ny > kMaxExactCells) {
    return Status::InvalidArgument("exact_elements_across: " + std::to_string(across) +
                                   " elements across this patch make a grid of " +
                                   std::to_string(4 * grid.nx * grid.ny) + " elements; at most " +
                                   std::to_string(kMaxExactCells));
  }
  const contact::ExtrapolatedRolling x =
      contact::SolveExactRollingExtrapolated(contact::RollingOf(c, e), grid);
  if (!x.converged) {
    return Status::FailedPrecondition(
        "exact_elements_across: the exact theory's solve did not converge");
  }
  const double mu_n = c.friction_coefficient * c.normal_force_n;
  out->set_fx_n(x.totals.fx_n);
  out->set_fy_n(x.totals.fy_n);
  out->set_mz_n_m(x.totals.mz_n_m);
  out->set_work_global_n(x.totals.work_global_n);
  out->set_slip_area_fraction(x.slip_area_fraction);
  out->set_elements_across(static_cast<uint32_t>(across));
  out->set_refinement(x.refinement);
  out->set_fastsim_force_error(
      std::hypot(fastsim.fx_n - x.totals.fx_n, fastsim.fy_n - x.totals.fy_n) / mu_n);
  return Status::Ok();
}

}  // namespace

const char* CreepForceModelName(v1::CreepForceModel model) {
  return model == v1::CREEP_FORCE_MODEL_FASTSIM ? "fastsim" : "fastsim-exact";
}

Status EvaluateContact(const v1::EvaluateContactRequest& request,
                       v1::EvaluateContactResponse* response) {
  contact::ContactCase c;
  if (auto error = ToContactCase(request, &c)) return Status::InvalidArgument(*error);
  contact::FastsimField field(c.grid_nx, c.grid_ny);
  const contact::ContactEvaluation e = contact::EvaluateContact(c, &field);
  if (e.hertz != contact::HertzCondition::kOk) {
    return Status::FailedPrecondition(std::string("hertz: ") + contact::Describe(e.hertz));
  }
  response->set_fx_n(field.totals.fx_n);
  response->set_fy_n(field.totals.fy_n);
  response->set_mz_n_m(field.totals.mz_n_m);
  response->set_a_m(e.a_m);
  response->set_b_m(e.b_m);
  response->set_p0_pa(e.p0_pa);
  response->set_work_global_n(field.totals.work_global_n);
  response->set_work_local_n(field.work_local_n);
  response->set_k_hat(field.k_hat);
  response->set_slip_area_fraction(field.slip_area_fraction);
  for (size_t j = 0; j < field.strip_y_m.size(); ++j) {
    auto* strip = response->add_strips();
    strip->set_y_m(field.strip_y_m[j]);
    strip->set_work_n(field.k_hat * field.strip_work_n[j]);
  }
  response->set_friction_coefficient(c.friction_coefficient);
  response->set_grid_nx(static_cast<uint32_t>(field.nx));
  response->set_grid_ny(static_cast<uint32_t>(field.ny));
  response->set_creep_force_model(c.correction == contact::FastsimCorrection::kExact
                                      ? v1::CREEP_FORCE_MODEL_FASTSIM_EXACT
                                      : v1::CREEP_FORCE_MODEL_FASTSIM);
  v1::KalkerCoefficients* k = response->mutable_kalker();
  k->set_c11(field.coefficients.c11);
  k->set_c22(field.coefficients.c22);
  k->set_c23(field.coefficients.c23);
  k->set_c33(field.coefficients.c33);
  if (request.with_cells()) {
    for (size_t i = 0; i < field.work_n.size(); ++i) {
      v1::ContactCell* cell = response->add_cells();
      cell->set_x_m(field.x_m[i]);
      cell->set_y_m(field.y_m[i]);
      cell->set_area_m2(field.area_m2[i]);
      cell->set_px_pa(field.px_pa[i]);
      cell->set_py_pa(field.py_pa[i]);
      cell->set_slipping(field.slipping[i] != 0);
      cell->set_work_n(field.work_n[i]);
    }
  }
  if (request.exact_elements_across() > 0) {
    return SolveExact(c, e, field.totals, static_cast<int>(request.exact_elements_across()),
                      response->mutable_exact());
  }
  return Status::Ok();
}

namespace {

void ToProto(const geometry::SideContact& s, v1::ContactPoint* p) {
  p->set_rolling_radius_m(s.main.rolling_radius_m);
  p->set_contact_angle_rad(s.main.contact_angle_rad);
  p->set_wheel_y_m(s.main.wheel_y_m);
  p->set_rail_y_m(s.main.rail_y_m);
  p->set_wheel_transverse_radius_m(s.main.wheel_transverse_radius_m);
  p->set_rail_transverse_radius_m(s.main.rail_transverse_radius_m);
  p->set_tape_line_distance_m(s.main.tape_line_distance_m);
  p->set_flange_contact(s.main.flange_contact);
  p->set_two_point(s.two_point);
  if (s.two_point) {
    const geometry::ContactPoint& o = s.others[0];
    v1::SecondContact* second = p->mutable_second();
    second->set_rolling_radius_m(o.rolling_radius_m);
    second->set_contact_angle_rad(o.contact_angle_rad);
    second->set_wheel_y_m(o.wheel_y_m);
    second->set_rail_y_m(o.rail_y_m);
    second->set_gap_m(o.gap_m);
  }
}

// The finite ones of the equivalent conicities at `amplitudes` of the rolling radius difference
// `dr` at the shifts `ys`.
void AddConicity(const std::vector<double>& ys, const std::vector<double>& dr,
                 const std::vector<double>& amplitudes,
                 google::protobuf::RepeatedPtrField<v1::ConicityPoint>* out) {
  const auto conicity = geometry::EquivalentConicity(ys, dr, amplitudes);
  for (size_t i = 0; i < amplitudes.size(); ++i) {
    if (!std::isfinite(conicity[i])) continue;
    auto* c = out->Add();
    c->set_amplitude_m(amplitudes[i]);
    c->set_conicity(conicity[i]);
  }
}

}  // namespace

Status ComputeContactGeometry(const v1::ComputeContactGeometryRequest& request,
                              const ProfileLookup& lookup,
                              v1::ComputeContactGeometryResponse* response) {
  geometry::TrackSetup track;
  if (auto e = ToTrackSetup(request.track(), "track", &track)) return Status::InvalidArgument(*e);
  const double nominal_radius_m = track.left_nominal_radius_m;  // before the wheels' own
  geometry::GeometryOptions options;
  options.max_shift_m = request.max_shift_m() != 0 ? request.max_shift_m() : 0.015;
  options.shift_step_m = request.shift_step_m() != 0 ? request.shift_step_m() : 1e-4;
  options.wheelset_roll = !request.hold_level();
  if (!(options.max_shift_m > 0 && options.max_shift_m <= 0.05)) {
    return Status::InvalidArgument("max_shift_m: must be in (0, 0.05] m");
  }
  if (!(options.shift_step_m >= 1e-6 && options.shift_step_m <= options.max_shift_m) ||
      options.max_shift_m / options.shift_step_m > 20000) {
    return Status::InvalidArgument(
        "shift_step_m: must be in [1e-6 m, max_shift_m], at most 20000 shifts a side");
  }
  if (request.has_smoothing_wavelength_m()) {
    const double w = request.smoothing_wavelength_m();
    if (!(w >= 0 && w <= 0.05)) {
      return Status::FromFieldError(
          FieldError("smoothing_wavelength_m", "must be in [0, 0.05] m", w));
    }
    options.smoothing.cutoff_wavelength_m = w;
  }
  for (auto [field, radius, own] :
       {std::tuple{"left_nominal_radius_m", request.left_nominal_radius_m(),
                   &track.left_nominal_radius_m},
        std::tuple{"right_nominal_radius_m", request.right_nominal_radius_m(),
                   &track.right_nominal_radius_m}}) {
    if (radius == 0) continue;
    if (!(radius > 0.2 && radius < 1.0)) {
      return Status::FromFieldError(FieldError(field, "must be in (0.2, 1) m", radius));
    }
    *own = radius;
  }
  std::array<profile::Profile, 4> p;
  if (auto e = ResolveWheelsetProfiles(request.left_wheel(), request.right_wheel(),
                                       request.left_rail(), request.right_rail(), lookup, &p)) {
    return Status::InvalidArgument(*e);
  }
  const geometry::WheelsetGeometry g(p[0], p[1], p[2], p[3], track, options);
  const geometry::ContactTable table = g.CalcTable();
  std::vector<double> ys, dr;
  for (const auto& r : table.rows()) {
    v1::ContactGeometryRow* row = response->add_rows();
    row->set_y_w_m(r.y_w_m);
    row->set_roll_rad(r.roll_rad);
    row->set_vertical_m(r.vertical_m);
    row->set_delta_r_m(r.delta_r_m);
    ToProto(r.left, row->mutable_left());
    ToProto(r.right, row->mutable_right());
    ys.push_back(r.y_w_m);
    dr.push_back(r.delta_r_m);
  }
  // NaN in proto means "none": the table never reaches the flange.
  response->set_flange_contact_onset_left_m(
      table.flange_contact_onset_left_m().value_or(std::nan("")));
  response->set_flange_contact_onset_right_m(
      table.flange_contact_onset_right_m().value_or(std::nan("")));
  AddConicity(ys, dr, geometry::ConicityAmplitudes(options.max_shift_m),
              response->mutable_equivalent_conicity());
  v1::TrackGeometry* used = response->mutable_track();
  used->set_rail_cant_rad(track.rail_cant_rad);
  used->set_rail_gauge_m(track.rail_gauge_m);
  used->set_wheelset_gauge_m(track.flange_back_distance_m);
  used->set_nominal_rolling_radius_m(nominal_radius_m);
  used->set_gauge_depth_m(track.gauge_depth_m);
  return Status::Ok();
}

std::vector<v1::ConicityPoint> EquivalentConicity(const std::vector<double>& y_m,
                                                  const std::vector<double>& delta_r_m,
                                                  double max_amplitude_m) {
  google::protobuf::RepeatedPtrField<v1::ConicityPoint> points;
  AddConicity(y_m, delta_r_m, geometry::ConicityAmplitudes(max_amplitude_m), &points);
  return {points.begin(), points.end()};
}

}  // namespace wheelwear::api
