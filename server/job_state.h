// The one notion of a job state the pieces of the service share.
#pragma once

#include "wheelwear/v1/job.pb.h"

namespace wheelwear::server {

// A state from which nothing follows: SUCCEEDED, FAILED, CANCELLED, STOPPED.
inline bool IsTerminal(v1::JobState s) {
  return s == v1::JOB_STATE_SUCCEEDED || s == v1::JOB_STATE_FAILED ||
         s == v1::JOB_STATE_CANCELLED || s == v1::JOB_STATE_STOPPED;
}

}  // namespace wheelwear::server
