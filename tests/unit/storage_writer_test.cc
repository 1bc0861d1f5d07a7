// The writer of running jobs' events (storage/event_writer.h): order per job, batching into
// transactions on a real SQLite file, and the policy of its bound, with a disk held still by a
// gate in the commit.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <future>
#include <map>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>

#include "storage/event_writer.h"
#include "storage/stores.h"

namespace wheelwear::storage {
namespace {

using namespace std::chrono_literals;
using Item = EventWriter::Item;

// "S" + value, appended rather than written `"S" + std::to_string(...)`: GCC 12 at -O3 reports a
// bogus -Wrestrict inside char_traits.h for a one-character literal prepended to a temporary
// string (GCC bug 105329).
std::string Tagged(char tag, const std::string& value) {
  std::string out(1, tag);
  out += value;
  return out;
}

v1::JobEvent Progress(double t) {
  v1::JobEvent e;
  e.mutable_progress()->set_simulated_time_s(t);
  return e;
}

v1::JobEvent Snapshot(std::uint32_t sequence, int points = 10) {
  v1::JobEvent e;
  e.mutable_snapshot()->set_wheel(v1::WHEEL_LF);
  e.mutable_snapshot()->set_sequence(sequence);
  for (int i = 0; i < points; ++i) {
    e.mutable_snapshot()->add_y_m(1e-3 * i);
    e.mutable_snapshot()->add_z_m(0);
  }
  return e;
}

// A commit that records what it is given and, while closed, holds the writer inside it (a disk
// that does not answer).
class GatedCommit {
 public:
  void operator()(std::vector<Item>* batch) {
    std::unique_lock lock(mu_);
    ++entered_;
    cv_.notify_all();
    cv_.wait(lock, [this] { return open_; });
    for (auto& item : *batch) committed_.push_back(item);
  }
  void Open() {
    std::lock_guard lock(mu_);
    open_ = true;
    cv_.notify_all();
  }
  void WaitEntered(int n) {
    std::unique_lock lock(mu_);
    cv_.wait(lock, [&] { return entered_ >= n; });
  }
  std::vector<Item> committed() {
    std::lock_guard lock(mu_);
    return committed_;
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  bool open_ = false;
  int entered_ = 0;
  std::vector<Item> committed_;
};

TEST(EventWriterTest, FullQueueCoalescesProgressAndHoldsBackEverythingElse) {
  GatedCommit disk;
  EventWriterOptions options;
  options.max_events = 4;
  EventWriter writer([&](std::vector<Item>* b) { disk(b); }, options);

  writer.Append("j", Snapshot(1));
  disk.WaitEntered(1);  // the writer holds snapshot 1 and waits on the disk; the queue is empty
  writer.Append("j", Progress(0.5));
  writer.Append("j", Snapshot(2));
  writer.Append("j", Progress(1.0));
  const std::uint64_t t15 = writer.Append("j", Progress(1.5));  // the queue is full now
  // Full: newer progress of the same job takes the place of the queued progress event behind
  // which nothing of that job waits. These return at once although the disk does not answer.
  EXPECT_EQ(writer.Append("j", Progress(2.0)), t15);
  EXPECT_EQ(writer.Append("j", Progress(2.5)), t15);
  EXPECT_EQ(writer.stats().coalesced, 2u);
  EXPECT_EQ(writer.stats().queued, 4u);

  // A snapshot is never dropped: its producer waits for room.
  std::atomic<bool> snapshot_queued{false};
  std::thread producer([&] {
    writer.Append("j", Snapshot(3));
    snapshot_queued = true;
  });
  // Progress of a job with nothing queued cannot be coalesced: it waits as well.
  std::atomic<bool> other_queued{false};
  std::thread other([&] {
    writer.Append("k", Progress(0.5));
    other_queued = true;
  });
  std::this_thread::sleep_for(200ms);
  EXPECT_FALSE(snapshot_queued);
  EXPECT_FALSE(other_queued);

  disk.Open();
  producer.join();
  other.join();
  writer.Stop();

  std::vector<std::string> j_events;
  int k_events = 0;
  for (const Item& item : disk.committed()) {
    if (item.job_id == "k") {
      ++k_events;
      continue;
    }
    j_events.push_back(item.event.has_snapshot()
                           ? Tagged('S', std::to_string(item.event.snapshot().sequence()))
                           : Tagged('P', std::to_string(item.event.progress().simulated_time_s())));
  }
  // In the order appended; the last progress report survives in the place of 1.5 s.
  EXPECT_EQ(j_events,
            (std::vector<std::string>{"S1", "P0.500000", "S2", "P1.000000", "P2.500000", "S3"}));
  EXPECT_EQ(k_events, 1);
  const EventWriterStats stats = writer.stats();
  EXPECT_EQ(stats.appended, 9u);
  EXPECT_EQ(stats.committed, 7u);  // appended less coalesced
  EXPECT_GE(stats.waited_s, 0.15);
  EXPECT_LE(stats.max_queued, 4u);
}

TEST(EventWriterTest, ByteBoundHoldsBackButAnOversizedEventGoesAlone) {
  GatedCommit disk;
  EventWriterOptions options;
  options.max_bytes = 20000;  // a snapshot of 1000 points is about 16 kB, of 2000 about 32 kB
  EventWriter writer([&](std::vector<Item>* b) { disk(b); }, options);
  writer.Append("j", Snapshot(1));
  disk.WaitEntered(1);
  writer.Append("j", Snapshot(2, 2000));  // over the bound by itself, into the empty queue
  std::atomic<bool> queued{false};
  std::thread producer([&] {
    writer.Append("j", Snapshot(3, 1000));
    queued = true;
  });
  std::this_thread::sleep_for(100ms);
  EXPECT_FALSE(queued);
  disk.Open();
  producer.join();
  writer.Stop();
  ASSERT_EQ(disk.committed().size(), 3u);
  EXPECT_EQ(disk.committed()[2].event.snapshot().sequence(), 3u);
}

// A checkpoint waits for room like a snapshot, and progress behind it cannot be merged into
// progress before it: the checkpoint stays behind exactly the events appended before it.
TEST(EventWriterTest, ACheckpointKeepsItsPlaceAndIsNeverDropped) {
  GatedCommit disk;
  EventWriterOptions options;
  options.max_events = 2;
  EventWriter writer([&](std::vector<Item>* b) { disk(b); }, options);
  writer.Append("j", Snapshot(1));
  disk.WaitEntered(1);
  writer.Append("j", Progress(0.5));
  auto cp = std::make_shared<v1::EngineCheckpoint>();
  cp->set_simulated_time_s(0.5);
  writer.Append("j", cp);  // the queue is full now
  std::atomic<bool> queued{false};
  std::thread producer([&] {
    writer.Append("j", Progress(1.0));
    writer.Append("j", std::make_shared<v1::EngineCheckpoint>());
    queued = true;
  });
  std::this_thread::sleep_for(100ms);
  EXPECT_FALSE(queued);
  EXPECT_EQ(writer.stats().coalesced, 0u);
  disk.Open();
  producer.join();
  writer.Stop();
  std::vector<std::string> order;
  for (const Item& item : disk.committed()) {
    order.push_back(item.checkpoint ? "C"
                    : item.event.has_snapshot()
                        ? "S"
                        : Tagged('P', std::to_string(static_cast<int>(
                                          2 * item.event.progress().simulated_time_s()))));
  }
  EXPECT_EQ(order, (std::vector<std::string>{"S", "P1", "C", "P2", "C"}));
}

TEST(EventWriterTest, WaitCommittedReturnsOnlyAfterTheCommit) {
  GatedCommit disk;
  EventWriter writer([&](std::vector<Item>* b) { disk(b); });
  const std::uint64_t ticket = writer.Append("j", Snapshot(1));
  auto waited = std::async(std::launch::async, [&] { writer.WaitCommitted(ticket); });
  EXPECT_EQ(waited.wait_for(100ms), std::future_status::timeout);
  disk.Open();
  waited.get();
  EXPECT_EQ(disk.committed().size(), 1u);
  writer.Stop();
  // Stopped: an event is committed on the caller's thread before Append returns.
  writer.Append("j", Snapshot(2));
  EXPECT_EQ(disk.committed().size(), 2u);
}

// Three jobs' producers writing into a real SQLite file, each event given its job's next seq in
// the commit (as the daemon does): every event is stored, each job's in its order, in far fewer
// transactions than events.
TEST(EventWriterTest, BatchesIntoTransactionsOnARealDatabaseKeepingEachJobsOrder) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("wheelwear-writer-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::unique_ptr<Database> db;
  ASSERT_TRUE(Database::Open(dir / "w.db", &db).ok());
  const std::vector<std::string> jobs = {"j-1", "j-2", "j-3"};
  for (const auto& id : jobs) {
    v1::Job j;
    j.set_job_id(id);
    v1::Job existing;
    ASSERT_TRUE(JobStore(db.get()).Create(j, 0, &existing).ok());
  }
  std::map<std::string, std::uint64_t> seq;
  int failed = 0;
  EventWriterOptions options;
  options.max_events = 1u << 20;  // no coalescing here
  EventWriter writer(
      [&](std::vector<Item>* batch) {
        const Status s = db->Transaction("batch", [&] {
          for (auto& item : *batch) {
            item.event.set_seq(++seq[item.job_id]);
            if (Status a = EventLog(db.get()).Append(item.job_id, {item.event}); !a.ok()) return a;
          }
          return Status::Ok();
        });
        failed += s.ok() ? 0 : 1;
      },
      options);
  constexpr int kEvents = 3000;
  std::vector<std::thread> producers;
  for (const auto& id : jobs) {
    producers.emplace_back([&writer, id] {
      for (int i = 0; i < kEvents; ++i) {
        writer.Append(id, i % 10 == 9 ? Snapshot(static_cast<std::uint32_t>(i)) : Progress(i));
      }
    });
  }
  for (auto& t : producers) t.join();
  writer.Stop();
  EXPECT_EQ(failed, 0);
  const EventWriterStats stats = writer.stats();
  EXPECT_EQ(stats.committed, 3u * kEvents);
  EXPECT_EQ(stats.coalesced, 0u);
  EXPECT_LT(stats.batches, stats.committed / 4);  // producers outpace commits: batches form
  for (const auto& id : jobs) {
    std::vector<v1::JobEvent> stored;
    ASSERT_TRUE(EventLog(db.get()).ReadAfter(id, 0, 2 * kEvents, &stored).ok());
    ASSERT_EQ(stored.size(), static_cast<size_t>(kEvents)) << id;
    for (int i = 0; i < kEvents; ++i) {
      const v1::JobEvent& e = stored[static_cast<size_t>(i)];
      EXPECT_EQ(e.seq(), static_cast<std::uint64_t>(i + 1));
      if (i % 10 == 9) {
        EXPECT_EQ(e.snapshot().sequence(), static_cast<std::uint32_t>(i)) << id;
      } else {
        EXPECT_EQ(e.progress().simulated_time_s(), i) << id;
      }
    }
  }
  db.reset();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace wheelwear::storage
