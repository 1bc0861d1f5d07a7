// base::UsableCores counts the CPUs of the affinity mask, as a Slurm task or `taskset` sets it.
#include <sched.h>

#include <thread>

#include <gtest/gtest.h>

#include "base/cores.h"

namespace wheelwear::base {
namespace {

TEST(UsableCores, FollowsTheAffinityMask) {
  cpu_set_t all;
  CPU_ZERO(&all);
  ASSERT_EQ(sched_getaffinity(0, sizeof all, &all), 0);
  const int count = CPU_COUNT(&all);
  EXPECT_EQ(UsableCores(), count);
  const unsigned machine = std::thread::hardware_concurrency();
  if (machine > 0) {
    EXPECT_LE(UsableCores(), static_cast<int>(machine));
  }

  // Pinned to one of its CPUs, the thread may use one core; unpinned, all of them again.
  size_t first = 0;
  while (!CPU_ISSET(first, &all)) ++first;
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(first, &one);
  ASSERT_EQ(sched_setaffinity(0, sizeof one, &one), 0);
  EXPECT_EQ(UsableCores(), 1);
  ASSERT_EQ(sched_setaffinity(0, sizeof all, &all), 0);
  EXPECT_EQ(UsableCores(), count);
}

}  // namespace
}  // namespace wheelwear::base
