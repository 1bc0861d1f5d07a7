// Both wheels of a wheelset at a prescribed position (issue 17, part 4): the request of the
// EvaluateWheelsetContact RPC and of `wheelwear wheelset-contact`, which calls this directly
// when no daemon is named, so that both answer alike (docs/model.md, "Wheelset contact at a
// position").
#pragma once

#include "api/jobspec.h"
#include "base/status.h"
#include "wheelwear/v1/contact.pb.h"

namespace wheelwear::api {

// Validates and evaluates; INVALID_ARGUMENT "field: reason (got value)" for bad input.
Status EvaluateWheelsetContact(const wheelwear::v1::EvaluateWheelsetContactRequest& request,
                               const ProfileLookup& lookup,
                               wheelwear::v1::EvaluateWheelsetContactResponse* response);

}  // namespace wheelwear::api
