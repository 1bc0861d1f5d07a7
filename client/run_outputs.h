// The outputs of one job, written alike by `wheelwear run` (a local run) and `wheelwear fetch`
// (a job of the daemon) from the same messages: summary.json, history.csv, lateral.svg and, with
// wear, every profile (profiles/LF_0000.txt, ...), profiles.svg and consecutive.svg; a life's
// life.csv and measures.svg instead of the history (docs/cases.md).
#pragma once

#include <string>
#include <vector>

#include "api/outputs.h"
#include "wheelwear/v1/job.pb.h"

namespace wheelwear::client {

// A job's outputs as the API's messages: gathered from its events (a local run) or read back
// from the daemon (a fetched job).
struct RunRecord {
  wheelwear::v1::Result result;
  std::vector<std::string> history_columns;
  std::vector<double> history_values;  // row-major
  std::vector<wheelwear::v1::ProfileSnapshot> snapshots;
  std::vector<wheelwear::v1::WearDepth> wear_depth;  // none from a daemon that kept none

  // A time history chunk's values (its columns taken from the first).
  void AddHistory(const wheelwear::v1::HistoryChunk& chunk);
  // The part of the record an event carries (progress and state changes carry none).
  void Add(wheelwear::v1::JobEvent e);
};

// Writes the record's files into `out_dir` (a life's when its result has one); `c` and `spec`
// are the case. A file that cannot be written is a CommandError.
void WriteOutputs(const RunRecord& r, const api::CaseFacts& c, const wheelwear::v1::JobSpec& spec,
                  const std::string& out_dir);

}  // namespace wheelwear::client
