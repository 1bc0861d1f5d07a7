// The contact calls between the API and sim/contact and sim/geometry: EvaluateContact (one
// patch, as `wheelwear contact` and the RPC of that name) and ComputeContactGeometry (a
// wheelset's contact table, as the RPC). The CLI calls them in process and the daemon for its
// RPCs, so that both answer alike.
#pragma once

#include <vector>

#include "api/jobspec.h"
#include "base/status.h"
#include "wheelwear/v1/contact.pb.h"

namespace wheelwear::api {

// Hertz (or the given ellipse) and FASTSIM, with the cells and Kalker's exact theory beside it
// on request. INVALID_ARGUMENT naming the field for bad input; FAILED_PRECONDITION when the
// radii give a conformal or concave contact (no Hertz solution) or the exact theory's solve
// does not converge.
Status EvaluateContact(const wheelwear::v1::EvaluateContactRequest& request,
                       wheelwear::v1::EvaluateContactResponse* response);

// The wheelset's contact table over its shifts, the flange contact onsets and the EN 15302
// equivalent conicity. Profiles by name come from `lookup`; an unset right profile is the left
// one (each profile is in its own frame). INVALID_ARGUMENT naming the field for bad input.
Status ComputeContactGeometry(const wheelwear::v1::ComputeContactGeometryRequest& request,
                              const ProfileLookup& lookup,
                              wheelwear::v1::ComputeContactGeometryResponse* response);

// EN 15302's equivalent conicity of a rolling radius difference function (delta_r_m at the
// equally spaced shifts y_m) at the standard amplitudes up to `max_amplitude_m`, where defined.
std::vector<wheelwear::v1::ConicityPoint> EquivalentConicity(const std::vector<double>& y_m,
                                                             const std::vector<double>& delta_r_m,
                                                             double max_amplitude_m);

// "fastsim-exact" or "fastsim", as the outputs name a creep-force model (unspecified: the
// default, the exact theory's).
const char* CreepForceModelName(wheelwear::v1::CreepForceModel model);

}  // namespace wheelwear::api
