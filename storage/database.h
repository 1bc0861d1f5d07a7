// The daemon's SQLite database: one file, WAL mode, foreign keys on, a busy timeout, and a schema
// kept current by versioned migrations (PRAGMA user_version). No SQL lives outside storage/.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "base/status.h"
#include "storage/codec.h"

struct sqlite3;

namespace wheelwear::storage {

class Database {
 public:
  // The schema version this build writes; migrations bring any earlier file up to it.
  static constexpr int kSchemaVersion = 4;
  static constexpr const char* kFileName = "wheelwear.db";

  // Opens `path`, creating it when missing, and migrates it to kSchemaVersion. A file written by
  // a newer build (higher user_version) is refused with Code::kNewerSchema and left untouched.
  static Status Open(const std::filesystem::path& path, std::unique_ptr<Database>* out);

  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  int schema_version() const { return schema_version_; }
  // Runs `body` in one transaction (BEGIN IMMEDIATE ... COMMIT), rolled back when it fails;
  // `what` (e.g. "creating job j1") heads the message of a failure to begin or commit. Called
  // inside another transaction, `body` joins that one (so stores compose into one commit).
  Status Transaction(const std::string& what, const std::function<Status()>& body);
  // True inside Transaction (or another open transaction).
  bool in_transaction() const;
  // For the stores of storage/ only.
  sqlite3* handle() const { return db_; }
  const std::filesystem::path& path() const { return path_; }
  // Caps the file at about `bytes` (PRAGMA max_page_count): a write beyond fails with kFull, as
  // on a full disk. Never below the current size (SQLite keeps the file's pages). Returns the
  // cap in force, in bytes.
  Status SetMaxBytes(std::uint64_t bytes, std::uint64_t* in_force);
  // "wal" when write-ahead logging is in force.
  std::string journal_mode() const;
  // The bytes of the pages in use (the file's pages less its free ones): what the
  // --max-database-bytes quota counts, and what deleting jobs frees.
  Status UsedBytes(std::uint64_t* bytes);
  // For SnapshotStore: the last snapshots stored on this connection.
  SnapshotCache& snapshot_cache() { return snapshot_cache_; }

 private:
  Database(sqlite3* db, std::filesystem::path path) : db_(db), path_(std::move(path)) {}
  Status Migrate();

  sqlite3* db_ = nullptr;
  std::filesystem::path path_;
  int schema_version_ = 0;
  SnapshotCache snapshot_cache_;
};

}  // namespace wheelwear::storage
