#include "storage/database.h"

#include <algorithm>
#include <string>
#include <system_error>

#include <sqlite3.h>

#include "storage/schema.h"
#include "storage/statement.h"

namespace wheelwear::storage {
namespace {

Status Exec(sqlite3* db, const std::string& sql, const std::string& what) {
  char* err = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err);
  if (rc != SQLITE_OK) {
    std::string message = what + ": " + (err != nullptr ? err : sqlite3_errstr(rc));
    sqlite3_free(err);
    Status s = SqliteStatus(db, rc, what);
    return Status::Error(s.code(), message);
  }
  return Status::Ok();
}

Status QueryInt(sqlite3* db, const char* sql, int* out) {
  sqlite3_stmt* stmt = nullptr;
  int rc = sqlite3_prepare_v2(db, sql, -1, &stmt, nullptr);
  if (rc != SQLITE_OK) return SqliteStatus(db, rc, std::string("preparing ") + sql);
  rc = sqlite3_step(stmt);
  if (rc == SQLITE_ROW) {
    *out = sqlite3_column_int(stmt, 0);
    sqlite3_finalize(stmt);
    return Status::Ok();
  }
  sqlite3_finalize(stmt);
  return SqliteStatus(db, rc, std::string("running ") + sql);
}

}  // namespace

Status Database::Open(const std::filesystem::path& path, std::unique_ptr<Database>* out) {
  std::error_code ec;
  if (path.has_parent_path()) {
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec) {
      return Status::Error(
          Status::Code::kIoError,
          "cannot create data directory " + path.parent_path().string() + ": " + ec.message());
    }
  }
  sqlite3* raw = nullptr;
  const int rc =
      sqlite3_open_v2(path.c_str(), &raw,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX, nullptr);
  std::unique_ptr<Database> db(new Database(raw, path));
  if (rc != SQLITE_OK) return SqliteStatus(raw, rc, "opening database " + path.string());

  // A concurrent writer waits up to 5 s before a statement reports SQLITE_BUSY.
  sqlite3_busy_timeout(raw, 5000);
  // Reading the schema first also detects a file that is not a database at all.
  int version = 0;
  if (Status s = QueryInt(raw, "PRAGMA user_version", &version); !s.ok()) {
    return Status::Error(s.code(), "database " + path.string() + " is unreadable: " + s.message());
  }
  if (version > kSchemaVersion) {
    return Status::Error(Status::Code::kNewerSchema,
                         "database " + path.string() + " has schema version " +
                             std::to_string(version) + ", newer than this build's " +
                             std::to_string(kSchemaVersion) + ": upgrade wheelweard");
  }
  if (Status s = Exec(raw,
                      "PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL; "
                      "PRAGMA foreign_keys=ON;",
                      "configuring " + path.string());
      !s.ok()) {
    return s;
  }
  db->schema_version_ = version;
  if (Status s = db->Migrate(); !s.ok()) return s;
  *out = std::move(db);
  return Status::Ok();
}

Database::~Database() {
  if (db_ != nullptr) sqlite3_close(db_);
}

Status Database::Migrate() {
  const auto migrations = Migrations();
  while (schema_version_ < static_cast<int>(migrations.size())) {
    const int from = schema_version_;
    // One transaction per step: a crash leaves the file at `from` or at `from + 1`, never between.
    std::string sql = "BEGIN IMMEDIATE;\n";
    sql += migrations[static_cast<size_t>(from)];
    sql += "\nPRAGMA user_version = " + std::to_string(from + 1) + ";\nCOMMIT;";
    if (Status s = Exec(db_, sql, "migrating schema from version " + std::to_string(from));
        !s.ok()) {
      sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
      return s;
    }
    schema_version_ = from + 1;
  }
  return Status::Ok();
}

Status Database::Transaction(const std::string& what, const std::function<Status()>& body) {
  if (sqlite3_get_autocommit(db_) == 0) return body();  // the outer transaction commits
  if (Status s = Exec(db_, "BEGIN IMMEDIATE", what); !s.ok()) return s;
  Status s = body();
  if (s.ok()) s = Exec(db_, "COMMIT", what + " (commit)");
  if (!s.ok()) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  return s;
}

bool Database::in_transaction() const { return sqlite3_get_autocommit(db_) == 0; }

Status Database::SetMaxBytes(std::uint64_t bytes, std::uint64_t* in_force) {
  int page_size = 0;
  if (Status s = QueryInt(db_, "PRAGMA page_size", &page_size); !s.ok()) return s;
  const std::uint64_t pages = std::clamp<std::uint64_t>(
      bytes / static_cast<std::uint64_t>(page_size), 1, std::uint64_t{0x7fffffff});
  int max_pages = 0;
  const std::string sql = "PRAGMA max_page_count = " + std::to_string(pages);
  if (Status s = QueryInt(db_, sql.c_str(), &max_pages); !s.ok()) {
    return s;
  }
  *in_force = static_cast<std::uint64_t>(max_pages) * static_cast<std::uint64_t>(page_size);
  return Status::Ok();
}

Status Database::UsedBytes(std::uint64_t* bytes) {
  int page_size = 0;
  int pages = 0;
  int free_pages = 0;
  for (auto [sql, out] :
       {std::pair{"PRAGMA page_size", &page_size}, std::pair{"PRAGMA page_count", &pages},
        std::pair{"PRAGMA freelist_count", &free_pages}}) {
    if (Status s = QueryInt(db_, sql, out); !s.ok()) return s;
  }
  *bytes = static_cast<std::uint64_t>(std::max(pages - free_pages, 0)) *
           static_cast<std::uint64_t>(page_size);
  return Status::Ok();
}

std::string Database::journal_mode() const {
  sqlite3_stmt* stmt = nullptr;
  std::string mode;
  if (sqlite3_prepare_v2(db_, "PRAGMA journal_mode", -1, &stmt, nullptr) == SQLITE_OK &&
      sqlite3_step(stmt) == SQLITE_ROW) {
    mode = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
  }
  sqlite3_finalize(stmt);
  return mode;
}

}  // namespace wheelwear::storage
