// Values more than one model uses, each written once (issue 20).
#pragma once

namespace wheelwear::constants {

// The thesis' wheel and rail steel: E = 30e6 psi (206.8427 GPa, to the digits the thesis'
// program used) and Poisson's ratio 0.3; G = E / (2 (1 + nu)).
inline constexpr double kSteelYoungsModulus_pa = 206.8427e9;
inline constexpr double kSteelPoissonRatio = 0.3;
inline constexpr double kSteelShearModulus_pa =
    kSteelYoungsModulus_pa / (2 * (1 + kSteelPoissonRatio));

// A contact whose angle reaches 30 deg (0.5236 rad, as the thesis rounds it) is on the flange.
inline constexpr double kFlangeContactAngle_rad = 0.5236;

// The speeds a run accepts. Below 1 m/s the wheelsets' spin relaxes faster than RK4's stability
// allows at the step (its rate grows as 1 / V) and the step is taken in substeps whose number
// grows as 1 / V: a case at 1e-9 m/s would never end.
inline constexpr double kMinRunSpeed_m_per_s = 1.0;
inline constexpr double kMaxRunSpeed_m_per_s = 100.0;

}  // namespace wheelwear::constants
