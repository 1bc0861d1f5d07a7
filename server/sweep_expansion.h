// A sweep's jobs: one per combination of its parameters' values (the Cartesian product), made
// from the base case by setting each parameter's dotted path in its JSON form. Pure: nothing is
// stored here (the lifecycle stores the jobs in one transaction).
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <grpcpp/support/status.h>

#include "wheelwear/v1/service.pb.h"

namespace wheelwear::server {

// Validates one combination's spec; `field` prefixes the names in its messages.
using SpecCheck = std::function<grpc::Status(const v1::JobSpec& spec, const std::string& field)>;

// The jobs of `request`, not yet stored, the first parameter varying slowest: each with its
// spec, the request's labels, `sweep=<sweep_id>` and `<path>=<value>` for each parameter, and a
// new job id. At most `limit` combinations; INVALID_ARGUMENT naming the parameter, or the
// combination and its field, otherwise.
grpc::Status ExpandSweep(const v1::SubmitSweepRequest& request, size_t limit,
                         const std::string& sweep_id, const SpecCheck& check,
                         std::vector<v1::Job>* jobs);

}  // namespace wheelwear::server
