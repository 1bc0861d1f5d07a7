#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "storage/database.h"
#include "storage/schema.h"

namespace wheelwear::storage {
namespace {

class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "wheelwear-db-XXXXXX").string();
    path_ = mkdtemp(tmpl.data());
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// Reads PRAGMA user_version with SQLite directly, independently of Database.
int UserVersion(const std::filesystem::path& file) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db, "PRAGMA user_version", -1, &stmt, nullptr);
  int v = -1;
  if (sqlite3_step(stmt) == SQLITE_ROW) v = sqlite3_column_int(stmt, 0);
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return v;
}

void SetUserVersion(const std::filesystem::path& file, int version) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  const std::string sql = "PRAGMA user_version = " + std::to_string(version);
  ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
}

TEST(Database, CreatesFileWithCurrentSchemaInWalMode) {
  TempDir dir;
  const auto file = dir.path() / "nested" / Database::kFileName;
  std::unique_ptr<Database> db;
  Status s = Database::Open(file, &db);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(db->schema_version(), Database::kSchemaVersion);
  EXPECT_EQ(db->journal_mode(), "wal");
  db.reset();
  EXPECT_TRUE(std::filesystem::exists(file));
  EXPECT_EQ(UserVersion(file), Database::kSchemaVersion);
  EXPECT_EQ(static_cast<int>(Migrations().size()), Database::kSchemaVersion);
}

TEST(Database, ReopeningKeepsSchemaAndData) {
  TempDir dir;
  const auto file = dir.path() / Database::kFileName;
  {
    std::unique_ptr<Database> db;
    ASSERT_TRUE(Database::Open(file, &db).ok());
  }
  {
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open(file.c_str(), &raw), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(raw,
                           "INSERT INTO jobs (job_id, state, spec, created_at_ms) "
                           "VALUES ('j1', 'QUEUED', x'', 1)",
                           nullptr, nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(raw);
  }
  std::unique_ptr<Database> db;
  ASSERT_TRUE(Database::Open(file, &db).ok());
  EXPECT_EQ(db->schema_version(), Database::kSchemaVersion);
  db.reset();
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &raw), SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(raw, "SELECT count(*) FROM jobs", -1, &stmt, nullptr);
  ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(stmt, 0), 1);
  sqlite3_finalize(stmt);
  sqlite3_close(raw);
}

TEST(Database, RefusesNewerSchemaAndLeavesFileUntouched) {
  TempDir dir;
  const auto file = dir.path() / Database::kFileName;
  {
    std::unique_ptr<Database> db;
    ASSERT_TRUE(Database::Open(file, &db).ok());
  }
  SetUserVersion(file, Database::kSchemaVersion + 1);
  std::unique_ptr<Database> db;
  Status s = Database::Open(file, &db);
  EXPECT_EQ(s.code(), Status::Code::kNewerSchema);
  EXPECT_NE(s.message().find("newer"), std::string::npos) << s.message();
  EXPECT_EQ(db, nullptr);
  EXPECT_EQ(UserVersion(file), Database::kSchemaVersion + 1);
}

TEST(Database, RejectsAFileThatIsNotADatabase) {
  TempDir dir;
  const auto file = dir.path() / Database::kFileName;
  std::ofstream(file) << std::string(4096, 'x');
  std::unique_ptr<Database> db;
  Status s = Database::Open(file, &db);
  EXPECT_EQ(s.code(), Status::Code::kCorruption) << s.message();
  EXPECT_NE(s.message().find(file.string()), std::string::npos) << s.message();
}

TEST(Database, SchemaRejectsEventsOfUnknownJobs) {
  // The schema ties every event to its job: an event of a job that does not exist is refused
  // (foreign keys are per connection in SQLite; Database turns them on for its own).
  TempDir dir;
  const auto file = dir.path() / Database::kFileName;
  std::unique_ptr<Database> db;
  ASSERT_TRUE(Database::Open(file, &db).ok());
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, "PRAGMA foreign_keys=ON", nullptr, nullptr, nullptr), SQLITE_OK);
  const int rc = sqlite3_exec(
      raw, "INSERT INTO job_events (job_id, seq, type, event) VALUES ('none', 1, 'progress', x'')",
      nullptr, nullptr, nullptr);
  EXPECT_EQ(rc, SQLITE_CONSTRAINT);
  sqlite3_close(raw);
}

}  // namespace
}  // namespace wheelwear::storage

namespace wheelwear::storage {
namespace {

// A file written by every earlier build (schema version v, made by applying the first v
// migrations by hand, with a job in it) opens, is brought to the current version in place, and
// keeps its data.
TEST(Database, MigratesFromEveryEarlierVersionKeepingData) {
  const auto migrations = Migrations();
  for (int from = 1; from < Database::kSchemaVersion; ++from) {
    TempDir dir;
    const auto file = dir.path() / "old.db";
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open(file.c_str(), &raw), SQLITE_OK);
    for (int v = 0; v < from; ++v) {
      const std::string sql(migrations[static_cast<size_t>(v)]);
      ASSERT_EQ(sqlite3_exec(raw, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << v;
    }
    ASSERT_EQ(sqlite3_exec(raw,
                           "INSERT INTO jobs (job_id, state, spec, created_at_ms) "
                           "VALUES ('j-old', 'SUCCEEDED', x'', 1)",
                           nullptr, nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(raw);
    SetUserVersion(file, from);

    std::unique_ptr<Database> db;
    const Status s = Database::Open(file, &db);
    ASSERT_TRUE(s.ok()) << "from version " << from << ": " << s.message();
    EXPECT_EQ(db->schema_version(), Database::kSchemaVersion);
    sqlite3_stmt* stmt = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(db->handle(), "SELECT state FROM jobs WHERE job_id = 'j-old'", -1,
                                 &stmt, nullptr),
              SQLITE_OK);
    ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
    EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0)), "SUCCEEDED");
    sqlite3_finalize(stmt);
    // The tables of later versions are there.
    EXPECT_EQ(sqlite3_exec(db->handle(), "SELECT count(*) FROM sweeps", nullptr, nullptr, nullptr),
              SQLITE_OK);
    db.reset();
    EXPECT_EQ(UserVersion(file), Database::kSchemaVersion);
  }
}

// A transaction inside another joins it: a failure later in the outer one undoes the inner
// one's writes too.
TEST(Database, NestedTransactionsCommitOrRollBackAsOne) {
  TempDir dir;
  std::unique_ptr<Database> db;
  ASSERT_TRUE(Database::Open(dir.path() / "t.db", &db).ok());
  auto insert = [&](const char* id) {
    const std::string sql = std::string(
                                "INSERT INTO jobs (job_id, state, spec, created_at_ms) "
                                "VALUES ('") +
                            id + "', 'QUEUED', x'', 1)";
    return sqlite3_exec(db->handle(), sql.c_str(), nullptr, nullptr, nullptr) == SQLITE_OK
               ? Status::Ok()
               : Status::Error(Status::Code::kIoError, "insert failed");
  };
  const Status failed = db->Transaction("outer", [&] {
    Status inner = db->Transaction("inner", [&] { return insert("j-1"); });
    if (!inner.ok()) return inner;
    return Status::Error(Status::Code::kInvalidArgument, "outer fails after the inner commit");
  });
  EXPECT_FALSE(failed.ok());
  const Status ok = db->Transaction(
      "outer", [&] { return db->Transaction("inner", [&] { return insert("j-2"); }); });
  EXPECT_TRUE(ok.ok()) << ok.message();
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db->handle(), "SELECT group_concat(job_id) FROM jobs", -1, &stmt, nullptr);
  ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0)), "j-2");
  sqlite3_finalize(stmt);
}

}  // namespace
}  // namespace wheelwear::storage
