// summary.json: the one JSON form of a run's result, written by `wheelwear run` and printed by
// `wheelwear result --json`, so scripts read local and remote runs alike.
#pragma once

#include <nlohmann/json.hpp>

#include "api/outputs.h"
#include "wheelwear/v1/job.pb.h"

namespace wheelwear::client {

// summary.json's `life` section (life cases): its steps and each wheel's km to its limit.
nlohmann::json LifeJson(const wheelwear::v1::LifeResult& life);

// `c` and `spec` are the case the result is of.
nlohmann::json SummaryJson(const wheelwear::v1::Result& result, const api::CaseFacts& c,
                           const wheelwear::v1::JobSpec& spec);

}  // namespace wheelwear::client
