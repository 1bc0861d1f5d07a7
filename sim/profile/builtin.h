// Built-in profiles, each rebuilt from its published definition (docs/model.md, "Profiles"):
//   aar-1in20   AAR 1:20 wheel of the thesis (Cooperrider et al. 1981): 1:20 taper, 70 deg flank,
//               0.75 in throat radius, 1.00 in flange height; other dimensions assumed
//   heumann     Heumann wheel of the thesis (Elkins et al. 1986): as aar-1in20 with a compound
//               throat of growing radii (assumed), for the smoother tread-to-flange transition
//   s1002       European wheel, EN 13715 / UIC 510-2 piecewise definition
//   rail-132re  AREMA 132 RE rail head: 3 in wide; radii assumed (not public)
//   uic60       UIC 60 (60E1) rail head: R300, R80, R13 arcs, 1:20 side faces
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sim/profile/profile.h"

namespace wheelwear::profile {

std::vector<std::string> BuiltinProfileNames();
std::optional<Profile> BuiltinProfile(const std::string& name);

// Where the standard defines them: S1002's height F(S) above its datum (positive into the
// flange, S positive towards the field side, mm); docs/references.md section 4.
double S1002HeightMm(double s_mm);

// The flange back to taping line distance of a built-in wheel (m): S1002 70 mm; AAR and Heumann
// 2.75 in (assumed).
double BuiltinTapingLineFromFlangeBackM(const std::string& name);

}  // namespace wheelwear::profile
