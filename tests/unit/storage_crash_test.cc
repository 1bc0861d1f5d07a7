// The database under the failures issue 7 names, on real SQLite files: a writer killed with
// SIGKILL in the middle of heavy writing, a full database, concurrent readers while writing.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sqlite3.h>

#include "storage/stores.h"

namespace wheelwear::storage {
namespace {

using ::testing::HasSubstr;
constexpr int kEventsPerBatch = 100;

class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "wheelwear-crash-XXXXXX").string();
    path_ = mkdtemp(tmpl.data());
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

v1::Job Job(const std::string& id) {
  v1::Job j;
  j.set_job_id(id);
  j.mutable_spec()->set_speed_m_per_s(20.1168);
  return j;
}

// One transaction: a batch of progress events and the snapshot that goes with them.
Status WriteBatch(Database* db, std::uint64_t batch) {
  return db->Transaction("batch " + std::to_string(batch), [&] {
    std::vector<v1::JobEvent> events(kEventsPerBatch);
    for (int i = 0; i < kEventsPerBatch; ++i) {
      events[static_cast<size_t>(i)].set_seq(batch * kEventsPerBatch + static_cast<unsigned>(i) +
                                             1);
      events[static_cast<size_t>(i)].mutable_progress()->set_simulated_time_s(0.5 * i);
    }
    if (Status s = EventLog(db).Append("j-1", events); !s.ok()) return s;
    v1::ProfileSnapshot snapshot;
    snapshot.set_wheel(v1::WHEEL_LF);
    snapshot.set_sequence(static_cast<std::uint32_t>(batch));
    for (int i = 0; i < 1000; ++i) {
      snapshot.add_y_m(1e-4 * i);
      snapshot.add_z_m(1e-6 * i);
    }
    return SnapshotStore(db).Put("j-1", snapshot);
  });
}

std::string IntegrityCheck(const std::filesystem::path& file) {
  sqlite3* db = nullptr;
  sqlite3_open(file.c_str(), &db);
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &stmt, nullptr);
  std::string result = sqlite3_step(stmt) == SQLITE_ROW
                           ? reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0))
                           : "no answer";
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return result;
}

// A child writes batches as fast as it can and reports each commit on a pipe; it is killed
// with SIGKILL mid-stream. The file opens, passes integrity_check, and holds every batch
// reported committed, each whole (its 100 events and its snapshot), and no part of any other.
TEST(StorageCrash, SigkillMidWritingLosesNoCommittedTransactionAndLeavesNoPartialOne) {
  TempDir dir;
  const auto file = dir.path() / "crash.db";
  {
    std::unique_ptr<Database> db;
    ASSERT_TRUE(Database::Open(file, &db).ok());
    ASSERT_TRUE(JobStore(db.get()).Create(Job("j-1"), 1, nullptr).ok());
  }
  int pipe_fds[2];
  ASSERT_EQ(pipe(pipe_fds), 0);
  const pid_t child = fork();
  if (child == 0) {
    close(pipe_fds[0]);
    std::unique_ptr<Database> db;
    if (!Database::Open(file, &db).ok()) _exit(1);
    for (std::uint64_t batch = 0;; ++batch) {
      if (!WriteBatch(db.get(), batch).ok()) _exit(2);
      // Reported only once committed.
      if (write(pipe_fds[1], &batch, sizeof batch) != sizeof batch) _exit(3);
    }
  }
  close(pipe_fds[1]);
  std::uint64_t reported = 0;
  std::uint64_t batch = 0;
  int commits = 0;
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(1500);
  while (std::chrono::steady_clock::now() < until &&
         read(pipe_fds[0], &batch, sizeof batch) == sizeof batch) {
    reported = batch;
    ++commits;
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the writer stopped on its own (exit " << status << ")";
  // Commits the child made between our last read and the kill count as well: drain the pipe.
  while (read(pipe_fds[0], &batch, sizeof batch) == sizeof batch) reported = batch;
  close(pipe_fds[0]);
  ASSERT_GT(commits, 5) << "too few commits to be a test of heavy writing";

  EXPECT_EQ(IntegrityCheck(file), "ok");
  std::unique_ptr<Database> db;
  ASSERT_TRUE(Database::Open(file, &db).ok());
  std::uint64_t last_seq = 0;
  ASSERT_TRUE(EventLog(db.get()).LastSeq("j-1", &last_seq).ok());
  EXPECT_GE(last_seq, (reported + 1) * kEventsPerBatch);  // every reported batch is there
  EXPECT_EQ(last_seq % kEventsPerBatch, 0u) << "a partial batch of events";
  std::vector<v1::ProfileSnapshot> snapshots;
  ASSERT_TRUE(SnapshotStore(db.get()).History("j-1", v1::WHEEL_LF, 0, 0, &snapshots).ok());
  EXPECT_EQ(snapshots.size() * kEventsPerBatch, last_seq) << "events and snapshots disagree";
  // Every event reads back, in order, with no gap.
  std::uint64_t expected = 0;
  for (std::uint64_t after = 0; after < last_seq;) {
    std::vector<v1::JobEvent> page;
    ASSERT_TRUE(EventLog(db.get()).ReadAfter("j-1", after, 1000, &page).ok());
    ASSERT_FALSE(page.empty());
    for (const auto& e : page) EXPECT_EQ(e.seq(), ++expected);
    after = page.back().seq();
  }
}

// A database that cannot grow (max_page_count: SQLite's own "disk full") refuses the write
// with a clear error, rolls back the whole transaction and keeps everything committed before.
TEST(StorageCrash, AFullDatabaseRefusesClearlyAndKeepsCommittedData) {
  TempDir dir;
  const auto file = dir.path() / "full.db";
  std::unique_ptr<Database> db;
  ASSERT_TRUE(Database::Open(file, &db).ok());
  ASSERT_TRUE(JobStore(db.get()).Create(Job("j-1"), 1, nullptr).ok());
  ASSERT_TRUE(WriteBatch(db.get(), 0).ok());
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db->handle(), "PRAGMA page_count", -1, &stmt, nullptr);
  ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
  const int pages = sqlite3_column_int(stmt, 0);
  sqlite3_finalize(stmt);
  const std::string limit = "PRAGMA max_page_count = " + std::to_string(pages + 2);
  ASSERT_EQ(sqlite3_exec(db->handle(), limit.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
  Status full = Status::Ok();
  std::uint64_t batch = 1;
  for (; batch < 100 && full.ok(); ++batch) full = WriteBatch(db.get(), batch);
  EXPECT_EQ(full.code(), Status::Code::kFull) << full.message();
  EXPECT_THAT(full.message(), HasSubstr("full"));
  std::uint64_t last_seq = 0;
  ASSERT_TRUE(EventLog(db.get()).LastSeq("j-1", &last_seq).ok());
  EXPECT_EQ(last_seq, (batch - 1) * kEventsPerBatch) << "the failed batch left events behind";
  db.reset();
  EXPECT_EQ(IntegrityCheck(file), "ok");
  ASSERT_TRUE(Database::Open(file, &db).ok());  // and the file is usable again
  ASSERT_TRUE(WriteBatch(db.get(), batch - 1).ok());
}

// Readers on their own connections see committed batches, whole, while a writer goes on.
TEST(StorageCrash, ConcurrentReadersSeeOnlyWholeBatches) {
  TempDir dir;
  const auto file = dir.path() / "readers.db";
  std::unique_ptr<Database> writer;
  ASSERT_TRUE(Database::Open(file, &writer).ok());
  ASSERT_TRUE(JobStore(writer.get()).Create(Job("j-1"), 1, nullptr).ok());
  std::atomic<bool> done{false};
  std::atomic<int> partial{0};
  std::atomic<int> reads{0};
  std::vector<std::thread> readers;
  for (int r = 0; r < 3; ++r) {
    readers.emplace_back([&] {
      std::unique_ptr<Database> db;
      if (!Database::Open(file, &db).ok()) return;
      while (!done) {
        std::uint64_t last = 0;
        if (EventLog(db.get()).LastSeq("j-1", &last).ok()) {
          if (last % kEventsPerBatch != 0) ++partial;
          ++reads;
        }
      }
    });
  }
  for (std::uint64_t batch = 0; batch < 50; ++batch)
    ASSERT_TRUE(WriteBatch(writer.get(), batch).ok());
  done = true;
  for (auto& t : readers) t.join();
  EXPECT_EQ(partial, 0);
  EXPECT_GT(reads, 0);
}

}  // namespace
}  // namespace wheelwear::storage
