#include "server/contact_rpc.h"

#include <array>
#include <cmath>

#include "api/jobspec.h"
#include "sim/contact/evaluate.h"
#include "sim/geometry/wheelset_geometry.h"

namespace wheelwear::server {

grpc::Status EvaluateContact(const wheelwear::v1::EvaluateContactRequest& request,
                             wheelwear::v1::EvaluateContactResponse* response) {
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
  c.bound = request.bound() == wheelwear::v1::TRACTION_BOUND_ELLIPTIC
                ? contact::TractionBound::kElliptic
                : contact::TractionBound::kParabolic;
  if (auto error = api::ToFastsimCorrection(request.creep_force_model(), "creep_force_model",
                                            &c.correction)) {
    return {grpc::StatusCode::INVALID_ARGUMENT, *error};
  }
  if (request.has_ellipse()) {
    c.a_m = request.ellipse().a_m();
    c.b_m = request.ellipse().b_m();
  } else if (request.has_hertz()) {
    c.rolling_radius_m = request.hertz().rolling_radius_m();
    c.wheel_transverse_radius_m = request.hertz().wheel_transverse_radius_m();
    c.rail_transverse_radius_m = request.hertz().rail_transverse_radius_m();
    c.contact_angle_rad = request.hertz().contact_angle_rad();
  }
  if (auto error = contact::ValidateContactCase(c)) {
    return {grpc::StatusCode::INVALID_ARGUMENT, *error};
  }
  contact::FastsimField field(c.grid_nx, c.grid_ny);
  const contact::ContactEvaluation e = contact::EvaluateContact(c, &field);
  if (e.hertz != contact::HertzCondition::kOk) {
    return {grpc::StatusCode::FAILED_PRECONDITION,
            std::string("hertz: ") + contact::Describe(e.hertz)};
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
  return grpc::Status::OK;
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
}

}  // namespace

grpc::Status ComputeContactGeometry(const v1::ComputeContactGeometryRequest& request,
                                    const api::ProfileLookup& lookup,
                                    v1::ComputeContactGeometryResponse* response) {
  auto invalid = [](const std::string& m) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, m);
  };
  geometry::TrackSetup track;
  if (auto e = api::ToTrackSetup(request.track(), &track)) return invalid(*e);
  geometry::GeometryOptions options;
  options.max_shift_m = request.max_shift_m() != 0 ? request.max_shift_m() : 0.015;
  options.shift_step_m = request.shift_step_m() != 0 ? request.shift_step_m() : 1e-4;
  options.wheelset_roll = !request.hold_level();
  if (!(options.max_shift_m > 0 && options.max_shift_m <= 0.05)) {
    return invalid("max_shift_m: must be in (0, 0.05] m");
  }
  if (!(options.shift_step_m >= 1e-6 && options.shift_step_m <= options.max_shift_m) ||
      options.max_shift_m / options.shift_step_m > 20000) {
    return invalid("shift_step_m: must be in [1e-6 m, max_shift_m], at most 20000 shifts a side");
  }
  std::array<profile::Profile, 4> p;
  if (auto e =
          api::ResolveWheelsetProfiles(request.left_wheel(), request.right_wheel(),
                                       request.left_rail(), request.right_rail(), lookup, &p)) {
    return invalid(*e);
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
  const auto amplitudes = geometry::ConicityAmplitudes(options.max_shift_m);
  const auto conicity = geometry::EquivalentConicity(ys, dr, amplitudes);
  for (size_t i = 0; i < amplitudes.size(); ++i) {
    if (!std::isfinite(conicity[i])) continue;
    auto* c = response->add_equivalent_conicity();
    c->set_amplitude_m(amplitudes[i]);
    c->set_conicity(conicity[i]);
  }
  return grpc::Status::OK;
}

}  // namespace wheelwear::server
