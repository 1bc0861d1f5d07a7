// EvaluateContact and ComputeContactGeometry: the requests mapped onto sim/contact and
// sim/geometry, the answers as `wheelwear contact` and `wheelwear geometry` give them. Pure
// functions, so that they are tested without a server.
#pragma once

#include <grpcpp/support/status.h>

#include "api/jobspec.h"
#include "wheelwear/v1/contact.pb.h"

namespace wheelwear::server {

// INVALID_ARGUMENT naming the field for bad input; FAILED_PRECONDITION when the radii give a
// conformal or concave contact (no Hertz solution).
grpc::Status EvaluateContact(const wheelwear::v1::EvaluateContactRequest& request,
                             wheelwear::v1::EvaluateContactResponse* response);

// The wheelset's contact table over its shifts, the flange contact onsets and the EN 15302
// equivalent conicity. Profiles by name come from `lookup`; an unset right profile is the left
// one (each profile is in its own frame). INVALID_ARGUMENT naming the field for bad input.
grpc::Status ComputeContactGeometry(const wheelwear::v1::ComputeContactGeometryRequest& request,
                                    const api::ProfileLookup& lookup,
                                    wheelwear::v1::ComputeContactGeometryResponse* response);

}  // namespace wheelwear::server
