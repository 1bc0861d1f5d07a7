#include "storage/schema.h"

#include <array>

namespace wheelwear::storage {
namespace {

// Version 1: the tables the daemon keeps. Whole messages that are only read back are stored as
// serialized protobuf (BLOB); everything that is filtered or sorted on has a real column.
constexpr std::string_view kV1 = R"sql(
CREATE TABLE profiles (
  profile_id     INTEGER PRIMARY KEY,
  name           TEXT NOT NULL UNIQUE,
  kind           TEXT NOT NULL CHECK (kind IN ('wheel', 'rail')),
  point_count    INTEGER NOT NULL CHECK (point_count >= 0),
  points         BLOB NOT NULL,           -- wheelwear.v1.Profile
  content_hash   TEXT NOT NULL,
  source         TEXT NOT NULL DEFAULT '',
  created_at_ms  INTEGER NOT NULL
);

CREATE TABLE jobs (
  job_id            TEXT PRIMARY KEY,
  client_request_id TEXT UNIQUE,
  state             TEXT NOT NULL,
  spec              BLOB NOT NULL,        -- wheelwear.v1.JobSpec
  error             TEXT NOT NULL DEFAULT '',
  progress          REAL NOT NULL DEFAULT 0,
  created_at_ms     INTEGER NOT NULL,
  started_at_ms     INTEGER,
  finished_at_ms    INTEGER
);
CREATE INDEX jobs_by_state ON jobs (state, created_at_ms);
CREATE INDEX jobs_by_created ON jobs (created_at_ms);

CREATE TABLE job_labels (
  job_id TEXT NOT NULL REFERENCES jobs (job_id) ON DELETE CASCADE,
  key    TEXT NOT NULL,
  value  TEXT NOT NULL,
  PRIMARY KEY (job_id, key)
);
CREATE INDEX job_labels_by_key ON job_labels (key, value);

CREATE TABLE job_events (
  job_id  TEXT NOT NULL REFERENCES jobs (job_id) ON DELETE CASCADE,
  seq     INTEGER NOT NULL CHECK (seq > 0),
  type    TEXT NOT NULL,
  event   BLOB NOT NULL,                  -- wheelwear.v1.JobEvent
  PRIMARY KEY (job_id, seq)
) WITHOUT ROWID;

CREATE TABLE profile_snapshots (
  job_id           TEXT NOT NULL REFERENCES jobs (job_id) ON DELETE CASCADE,
  wheel            TEXT NOT NULL CHECK (wheel IN ('LF', 'RF', 'LR', 'RR')),
  sequence         INTEGER NOT NULL CHECK (sequence >= 0),
  simulated_time_s REAL NOT NULL,
  distance_m       REAL NOT NULL,
  wear_volume_m3   REAL NOT NULL,
  points           BLOB NOT NULL,         -- wheelwear.v1.ProfileSnapshot
  PRIMARY KEY (job_id, wheel, sequence)
) WITHOUT ROWID;
CREATE INDEX profile_snapshots_by_distance ON profile_snapshots (job_id, wheel, distance_m);

CREATE TABLE results (
  job_id TEXT PRIMARY KEY REFERENCES jobs (job_id) ON DELETE CASCADE,
  result BLOB NOT NULL                    -- wheelwear.v1.Result
);

CREATE TABLE checkpoints (
  job_id           TEXT PRIMARY KEY REFERENCES jobs (job_id) ON DELETE CASCADE,
  last_seq         INTEGER NOT NULL,
  simulated_time_s REAL NOT NULL,
  state            BLOB NOT NULL          -- the engine's resumable state
);
)sql";

// Version 2: sweeps (one job per combination of parameter values) and the jobs handed to an
// executor other than the local pool (Slurm): its id for the job, the worker's token, and how far
// the worker's reports have been taken in.
constexpr std::string_view kV2 = R"sql(
CREATE TABLE sweeps (
  sweep_id          TEXT PRIMARY KEY,
  client_request_id TEXT UNIQUE,
  request           BLOB NOT NULL,        -- wheelwear.v1.SubmitSweepRequest
  created_at_ms     INTEGER NOT NULL
);

CREATE TABLE sweep_jobs (
  sweep_id TEXT NOT NULL REFERENCES sweeps (sweep_id) ON DELETE CASCADE,
  position INTEGER NOT NULL CHECK (position >= 0),
  job_id   TEXT NOT NULL UNIQUE REFERENCES jobs (job_id) ON DELETE CASCADE,
  PRIMARY KEY (sweep_id, position)
) WITHOUT ROWID;

CREATE TABLE executor_jobs (
  job_id          TEXT PRIMARY KEY REFERENCES jobs (job_id) ON DELETE CASCADE,
  executor        TEXT NOT NULL,
  external_id     TEXT NOT NULL DEFAULT '',  -- e.g. the Slurm job id, 123 or 123_4
  token           TEXT NOT NULL,
  reported_seq    INTEGER NOT NULL DEFAULT 0,
  submitted_at_ms INTEGER NOT NULL
);
CREATE INDEX executor_jobs_by_external ON executor_jobs (external_id);
)sql";

// Version 3: the attempt a Slurm job is at (a worker that died may be run again).
constexpr std::string_view kV3 = R"sql(
ALTER TABLE executor_jobs ADD COLUMN attempt INTEGER NOT NULL DEFAULT 1;
)sql";

// Version 4: snapshots stored once (the events refer to them) and compactly
// (storage/codec.h), in a rowid table: WITHOUT ROWID keeps about 1 kB of a row in its
// page and gives each longer one an overflow page of its own, half of which a 2 kB snapshot
// leaves empty. History events packed (codec.h). Rows written before keep encoding 0, a
// serialized message. And the bytes each job has stored, for its quota.
constexpr std::string_view kV4 = R"sql(
CREATE TABLE profile_snapshots_v4 (
  job_id           TEXT NOT NULL REFERENCES jobs (job_id) ON DELETE CASCADE,
  wheel            TEXT NOT NULL CHECK (wheel IN ('LF', 'RF', 'LR', 'RR')),
  sequence         INTEGER NOT NULL CHECK (sequence >= 0),
  simulated_time_s REAL NOT NULL,
  distance_m       REAL NOT NULL,
  wear_volume_m3   REAL NOT NULL,
  encoding         INTEGER NOT NULL DEFAULT 0 CHECK (encoding IN (0, 1, 2)),
  points           BLOB NOT NULL,
  UNIQUE (job_id, wheel, sequence)
);
INSERT INTO profile_snapshots_v4 (job_id, wheel, sequence, simulated_time_s, distance_m,
                                  wear_volume_m3, points)
  SELECT job_id, wheel, sequence, simulated_time_s, distance_m, wear_volume_m3, points
  FROM profile_snapshots;
DROP TABLE profile_snapshots;
ALTER TABLE profile_snapshots_v4 RENAME TO profile_snapshots;
CREATE INDEX profile_snapshots_by_distance ON profile_snapshots (job_id, wheel, distance_m);
ALTER TABLE job_events ADD COLUMN encoding INTEGER NOT NULL DEFAULT 0;
ALTER TABLE jobs ADD COLUMN stored_bytes INTEGER NOT NULL DEFAULT 0;
)sql";

constexpr std::array<std::string_view, 4> kMigrations = {kV1, kV2, kV3, kV4};

}  // namespace

std::span<const std::string_view> Migrations() { return kMigrations; }

}  // namespace wheelwear::storage
