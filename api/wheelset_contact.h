// Both wheels of a wheelset at a prescribed position (issue 17, part 4): the request of the
// EvaluateWheelsetContact RPC and of `wheelwear wheelset-contact`, which calls this directly
// when no daemon is named, so that both answer alike (docs/model.md, "Wheelset contact at a
// position").
#pragma once

#include <optional>
#include <string>

#include "api/jobspec.h"
#include "wheelwear/v1/contact.pb.h"

namespace wheelwear::api {

// Validates and evaluates; empty on success, else "field: reason (got value)".
std::optional<std::string> EvaluateWheelsetContact(
    const wheelwear::v1::EvaluateWheelsetContactRequest& request, const ProfileLookup& lookup,
    wheelwear::v1::EvaluateWheelsetContactResponse* response);

}  // namespace wheelwear::api
