// Wear along one wheel's profile (thesis chapter 4.2, eqs. 4.18-4.24, and 5.1): the strip-wise
// contact-patch work of each step is mapped onto the profile at the contact point and turned into
// wear volume per profile element; past the threshold the volume is removed from the profile,
// spread around the circumference, normal to the surface, smoothed, and exactly conserved.
#pragma once

#include <vector>

#include "sim/profile/profile.h"
#include "sim/profile/smooth.h"

namespace wheelwear::wear {

struct WearLaw {
  // Physical (4.22)-(4.24): volume = K_W x work x distance amplification; K_W in m^2/N
  // (McEwen and Harvey: 1.2e-9 in^2/lb = 1.74e-13 m^2/N).
  double wear_index_m2_per_n = 1.74e-13;
  double distance_amplification = 1.0;
  // The thesis' scale factor mode (section 5.1, Fig. 38): volume in in^3 = SC x work in ft-lb
  // (docs/model.md: our reading of the unit-less SC). Used when > 0.
  double scale_factor = 0.0;
  double update_threshold_m3 = 4.916e-7;  // 0.03 in^3 (section 5.1)
  double smoothing_wavelength_m = 4e-3;   // of the wear depth before it is applied
};

// Wear volume per joule of contact work under a law.
double VolumePerJoule(const WearLaw& law);

class WheelWear {
 public:
  WheelWear(const profile::Profile& new_profile, const WearLaw& law,
            const profile::SmoothingOptions& smoothing = {});

  // One step: strips at lateral positions `strip_y_m` of the contact patch (its y axis along the
  // track's left) carrying `strip_work_n` (work per unit distance rolled, K-hat applied) map onto
  // the profile at wheel_y + sign strip_y cos(delta), `mirror` for a right-hand wheel; `ds_m` is
  // the distance rolled. Adds to the accumulated volume.
  void Accumulate(double wheel_y_m, double contact_angle_rad, bool mirror,
                  const std::vector<double>& strip_y_m, const std::vector<double>& strip_work_n,
                  double ds_m);

  bool ready() const { return pending_volume_m3_ >= law_.update_threshold_m3; }
  double pending_volume_m3() const { return pending_volume_m3_; }

  // Removes the pending volume from the profile (radius `rolling_radius_m` for the circumference
  // of each element from its own radius, nominal at the taping line), and returns the new
  // profile. The removed volume equals the pending volume.
  const profile::Profile& Update(double nominal_radius_m);

  const profile::Profile& profile() const { return profile_; }
  int profile_changes() const { return changes_; }
  double work_j() const { return work_j_; }
  double removed_volume_m3() const { return removed_m3_; }
  double accumulated_volume_m3() const { return removed_m3_ + pending_volume_m3_; }
  // Volume removed by the last update, measured from the profiles (for the conservation check).
  double last_measured_removal_m3() const { return last_measured_m3_; }

  // What changes as the wear goes on: saved in a checkpoint, restored into a WheelWear made from
  // the same new profile and law, it goes on exactly as the original would.
  struct State {
    profile::Profile profile;
    std::vector<double> volume_m3;  // pending, per element
    double pending_volume_m3 = 0;
    double work_j = 0;
    double removed_m3 = 0;
    double last_measured_m3 = 0;
    int changes = 0;
  };
  State state() const;
  // False (and nothing changed) when `s` does not fit this wheel's grid.
  bool Restore(const State& s);

 private:
  WearLaw law_;
  profile::SmoothingOptions smoothing_;
  profile::Profile profile_;
  double y0_, step_;
  std::vector<double> volume_;  // pending volume per grid element
  double pending_volume_m3_ = 0;
  double work_j_ = 0;
  double removed_m3_ = 0;
  double last_measured_m3_ = 0;
  int changes_ = 0;
};

}  // namespace wheelwear::wear
