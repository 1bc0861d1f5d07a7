// One job's simulation as the API's events: progress (every 0.5 s of simulated time), each
// profile snapshot, the decimated time history in chunks, then the result and the final state.
// Shared by the daemon's local workers, by `wheelweard worker` (the Slurm executor) and by
// `wheelwear run`, so a job yields the same events and the same result wherever it ran.
#pragma once

#include <chrono>
#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "api/jobspec.h"
#include "base/status.h"
#include "sim/simulation/life.h"
#include "sim/simulation/simulation.h"
#include "wheelwear/v1/job.pb.h"

namespace wheelwear::api {

// The values of the time history per history event (and of the wear depth per wear-depth
// event) at most: 32 KiB, within the smallest message limit a daemon may be given
// (--max-message-bytes 64 KiB) with the column names beside them.
inline constexpr size_t kHistoryChunkValues = 4096;

// Receives progress, snapshot and history events as the run makes them, each with its run_index;
// returning false stops the run at its next progress report (it then ends as cancelled).
using JobEventSink = std::function<bool(wheelwear::v1::JobEvent event)>;

struct JobRunOutcome {
  bool cancelled = false;  // the sink stopped it
  // The result (unless cancelled) and the final state change, in that order.
  std::vector<wheelwear::v1::JobEvent> final_events;
};

// A stored checkpoint read back for its case: a run's engine state, or a life's.
using EngineState = std::variant<simulation::Checkpoint, simulation::LifeCheckpoint>;

// Checkpoints of a run: `due` is asked after each progress report (a life's: after each step;
// also after the one the sink refused, which stops the run), `save` gets the state with the
// run_index of the last event before it; `resume` goes on from a stored one (read by
// CheckpointFromProto), whose last event before it was `resume_run_index`.
struct JobCheckpoints {
  std::function<bool()> due;
  std::function<void(wheelwear::v1::EngineCheckpoint)> save;
  const EngineState* resume = nullptr;
  std::uint64_t resume_run_index = 0;
};

// A `due` that says yes once `interval` of wall-clock time has passed since its last yes (or
// since it was made), and always while `*force` is true.
std::function<bool()> CheckpointEvery(std::chrono::milliseconds interval,
                                      const bool* force = nullptr);

JobRunOutcome RunJob(const simulation::Case& c, const JobEventSink& sink,
                     const JobCheckpoints& checkpoints = {});

// A spec run to its end in this process as a daemon's worker runs it (`wheelwear run`): validated
// and resolved first, its profiles the built-ins and what `find` gives (INVALID_ARGUMENT naming
// the field), then its events to `sink`.
Status RunSpec(const wheelwear::v1::JobSpec& spec, const ProfileFinder& find,
               const JobEventSink& sink, JobRunOutcome* out);

// The engine's checkpoint as stored, and back (for the case it was taken of; false when it does
// not fit that case).
wheelwear::v1::EngineCheckpoint CheckpointToProto(const simulation::Checkpoint& cp);
wheelwear::v1::EngineCheckpoint CheckpointToProto(const simulation::LifeCheckpoint& cp);
bool CheckpointFromProto(const wheelwear::v1::EngineCheckpoint& proto, const simulation::Case& c,
                         EngineState* state);
// Where a stored checkpoint is, for the log and the job's state reason: "t = 1.500 s", or a
// life's "1234 km".
std::string CheckpointPlace(const wheelwear::v1::EngineCheckpoint& proto);

// The job state a final event list ends in.
wheelwear::v1::JobState FinalState(const JobRunOutcome& outcome);

}  // namespace wheelwear::api
