// The event hub in process (server/event_hub.h): events published only at their commit and in
// order, dropped at a rollback, bounded per job, light copies made once, and waiters woken by a
// publication, by the deadline or by Close.
#include "server/event_hub.h"

#include <atomic>
#include <future>
#include <thread>

#include <gtest/gtest.h>

namespace wheelwear::server {
namespace {

using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

v1::JobEvent Progress(std::uint64_t seq) {
  v1::JobEvent e;
  e.set_seq(seq);
  e.mutable_progress()->set_fraction(0.01 * static_cast<double>(seq));
  return e;
}

v1::JobEvent Snapshot(std::uint64_t seq, int points) {
  v1::JobEvent e;
  e.set_seq(seq);
  for (int i = 0; i < points; ++i) {
    e.mutable_snapshot()->add_y_m(0.001 * i);
    e.mutable_snapshot()->add_z_m(0.0);
  }
  return e;
}

std::vector<std::uint64_t> Seqs(const std::vector<EventHub::EventPtr>& events) {
  std::vector<std::uint64_t> seqs;
  for (const auto& e : events) seqs.push_back(e->seq());
  return seqs;
}

TEST(EventHub, StagedEventsAppearOnlyAtTheirCommitInOrder) {
  EventHub hub;
  hub.Add("j", Progress(1));
  hub.Stage("j", Progress(2));
  hub.Stage("j", Progress(3));
  std::vector<EventHub::EventPtr> seen;
  ASSERT_TRUE(hub.Recent("j", 0, false, 100, &seen));
  EXPECT_EQ(Seqs(seen), (std::vector<std::uint64_t>{1}));
  EXPECT_EQ(hub.LatestSeq("j"), 1u);
  const auto published = hub.Publish(true);
  ASSERT_EQ(published.size(), 2u);
  EXPECT_EQ(published[0].first, "j");
  seen.clear();
  ASSERT_TRUE(hub.Recent("j", 1, false, 100, &seen));
  EXPECT_EQ(Seqs(seen), (std::vector<std::uint64_t>{2, 3}));
  seen.clear();
  ASSERT_TRUE(hub.Recent("j", 0, false, 2, &seen));  // at most `max`
  EXPECT_EQ(Seqs(seen), (std::vector<std::uint64_t>{1, 2}));
  EXPECT_EQ(hub.LatestSeq("j"), 3u);
}

TEST(EventHub, ARollbackDropsTheStagedEventsAndSendsReadersToStorage) {
  EventHub hub;
  hub.Add("j", Progress(1));
  hub.Stage("j", Progress(2));
  EXPECT_EQ(hub.Publish(false).size(), 1u);
  std::vector<EventHub::EventPtr> seen;
  EXPECT_FALSE(hub.Recent("j", 0, false, 100, &seen));
  EXPECT_TRUE(seen.empty());
  EXPECT_EQ(hub.LatestSeq("j"), 1u);
  EXPECT_TRUE(hub.Publish(true).empty());  // nothing staged any more
}

TEST(EventHub, KeepsTheNewestEventsOfEachJobWithinItsBounds) {
  EventHub hub(EventHub::Limits{4, 1 << 20});
  for (std::uint64_t seq = 1; seq <= 10; ++seq) hub.Add("j", Progress(seq));
  std::vector<EventHub::EventPtr> seen;
  EXPECT_FALSE(hub.Recent("j", 0, false, 100, &seen));  // 1..6 are gone: storage has them
  ASSERT_TRUE(hub.Recent("j", 6, false, 100, &seen));
  EXPECT_EQ(Seqs(seen), (std::vector<std::uint64_t>{7, 8, 9, 10}));

  // By bytes: 100 kB snapshots with a 250 kB bound keep two.
  EventHub small(EventHub::Limits{1024, 250000});
  for (std::uint64_t seq = 1; seq <= 5; ++seq) small.Add("k", Snapshot(seq, 6000));
  seen.clear();
  EXPECT_FALSE(small.Recent("k", 2, false, 100, &seen));
  ASSERT_TRUE(small.Recent("k", 3, false, 100, &seen));
  EXPECT_EQ(Seqs(seen), (std::vector<std::uint64_t>{4, 5}));
}

TEST(EventHub, AnEndedJobIsReadFromStorage) {
  EventHub hub;
  hub.Add("j", Progress(1));
  v1::JobEvent end;
  end.set_seq(2);
  end.mutable_state()->set_state(v1::JOB_STATE_SUCCEEDED);
  hub.Add("j", end);
  std::vector<EventHub::EventPtr> seen;
  EXPECT_FALSE(hub.Recent("j", 0, false, 100, &seen));
  EXPECT_EQ(hub.jobs_held(), 0u);
  EXPECT_EQ(hub.LatestSeq("j"), 2u);
  hub.Forget("j");
  EXPECT_EQ(hub.LatestSeq("j"), 0u);
}

TEST(EventHub, LightCopiesLeaveOutThePointsAndAreMadeOnce) {
  EventHub hub;
  hub.Add("j", Snapshot(1, 100));
  hub.Add("j", Progress(2));
  std::vector<EventHub::EventPtr> first, second, whole;
  ASSERT_TRUE(hub.Recent("j", 0, true, 100, &first));
  ASSERT_TRUE(hub.Recent("j", 0, true, 100, &second));
  ASSERT_TRUE(hub.Recent("j", 0, false, 100, &whole));
  ASSERT_EQ(first.size(), 2u);
  EXPECT_EQ(first[0]->snapshot().y_m_size(), 0);
  EXPECT_EQ(whole[0]->snapshot().y_m_size(), 100);
  EXPECT_EQ(first[0].get(), second[0].get());  // shared by every light watcher
  EXPECT_EQ(first[1].get(), whole[1].get());   // not a snapshot: the event itself
}

TEST(EventHub, LightCopiesOfWearDepthsKeepOnlyTheirWheelAndFirstElement) {
  EventHub hub;
  v1::JobEvent e;
  e.set_seq(1);
  e.mutable_wear_depth()->set_wheel(v1::WHEEL_RR);
  e.mutable_wear_depth()->set_first_element(40);
  e.mutable_wear_depth()->add_y_m(0.01);
  e.mutable_wear_depth()->add_laws()->add_depth_mm_per_10000km(0.5);
  hub.Add("j", e);
  std::vector<EventHub::EventPtr> light, whole;
  ASSERT_TRUE(hub.Recent("j", 0, true, 100, &light));
  ASSERT_TRUE(hub.Recent("j", 0, false, 100, &whole));
  ASSERT_EQ(light.size(), 1u);
  EXPECT_EQ(light[0]->wear_depth().wheel(), v1::WHEEL_RR);
  EXPECT_EQ(light[0]->wear_depth().first_element(), 40u);
  EXPECT_EQ(light[0]->wear_depth().y_m_size(), 0);
  EXPECT_EQ(light[0]->wear_depth().laws_size(), 0);
  EXPECT_EQ(whole[0]->wear_depth().laws_size(), 1);
}

TEST(EventHub, WaitersWakeAtAPublicationTheDeadlineOrClose) {
  EventHub hub;
  hub.Add("j", Progress(1));
  EXPECT_TRUE(hub.WaitNewer("j", 0, Clock::now()));  // already there
  const auto start = Clock::now();
  EXPECT_FALSE(hub.WaitNewer("j", 1, start + milliseconds(50)));
  EXPECT_GE(Clock::now() - start, milliseconds(50));

  // Twenty waiters, one publication of the job they wait for (another job's wakes none).
  std::atomic<int> woken{0};
  std::vector<std::thread> waiters;
  for (int i = 0; i < 20; ++i) {
    waiters.emplace_back([&] {
      if (hub.WaitNewer("j", 1, Clock::now() + std::chrono::seconds(20))) ++woken;
    });
  }
  std::this_thread::sleep_for(milliseconds(50));
  hub.Add("other", Progress(5));
  std::this_thread::sleep_for(milliseconds(50));
  EXPECT_EQ(woken.load(), 0);
  hub.Stage("j", Progress(2));
  hub.Publish(true);
  for (auto& t : waiters) t.join();
  EXPECT_EQ(woken.load(), 20);

  auto late = std::async(std::launch::async, [&] {
    return hub.WaitNewer("j", 2, Clock::now() + std::chrono::seconds(20));
  });
  std::this_thread::sleep_for(milliseconds(50));
  const auto closed_at = Clock::now();
  hub.Close();
  EXPECT_FALSE(late.get());
  EXPECT_LT(Clock::now() - closed_at, std::chrono::seconds(5));
  EXPECT_FALSE(hub.WaitNewer("j", 2, Clock::now() + std::chrono::seconds(20)));  // and later
}

// The reactors' face: a one-shot notification at the job's next publication (not another
// job's), none when the event is there already, none after Unsubscribe, every one at Close.
TEST(EventHub, SubscriptionsFireOnceAtTheJobsNextEventOrAtClose) {
  EventHub hub;
  hub.Add("j", Progress(1));
  int fired = 0;
  EXPECT_EQ(hub.Subscribe("j", 0, [&] { ++fired; }), 0u);  // seq 1 is newer: read it now
  EXPECT_NE(hub.Subscribe("j", 1, [&] { ++fired; }), 0u);
  const std::uint64_t dropped = hub.Subscribe("j", 1, [&] { fired += 100; });
  EXPECT_EQ(hub.subscriptions(), 2u);
  hub.Unsubscribe(dropped);
  hub.Add("other", Progress(7));
  EXPECT_EQ(fired, 0);
  hub.Stage("j", Progress(2));
  EXPECT_EQ(fired, 0);  // staged, not committed
  hub.Publish(true);
  EXPECT_EQ(fired, 1);
  EXPECT_EQ(hub.subscriptions(), 0u);
  hub.Add("j", Progress(3));
  EXPECT_EQ(fired, 1);  // one-shot

  EXPECT_NE(hub.Subscribe("j", 3, [&] { fired += 10; }), 0u);
  hub.Close();
  EXPECT_EQ(fired, 11);
  EXPECT_TRUE(hub.closed());
  EXPECT_EQ(hub.Subscribe("j", 3, [&] { ++fired; }), 0u);  // closed: nothing registered
}

}  // namespace
}  // namespace wheelwear::server
