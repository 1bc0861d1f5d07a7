// The daemon's small security helpers: which --listen addresses stay on this machine, and the
// data dir's lock (base/file_lock.h).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "base/file_lock.h"
#include "server/auth.h"

namespace wheelwear::server {
namespace {

using ::testing::HasSubstr;

TEST(ListenAddress, LoopbackHostsAndUnixSocketsOnly) {
  for (const char* local : {"127.0.0.1:50651", "127.1.2.3:0", "localhost:50651", "[::1]:50651",
                            "unix:/run/wheelweard.sock", "unix-abstract:wheelwear"}) {
    EXPECT_TRUE(IsLoopbackListenAddress(local)) << local;
  }
  for (const char* open : {"0.0.0.0:50651", "[::]:50651", ":50651", "10.0.0.5:50651",
                           "node1.example.org:50651", "128.0.0.1:1", "[2001:db8::1]:50651"}) {
    EXPECT_FALSE(IsLoopbackListenAddress(open)) << open;
  }
}

class FileLockTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/wheelwear-lock-XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

// flock(2) locks belong to the open file, so a second open in the same process is refused too.
TEST_F(FileLockTest, OneHolderAtATimeNamedByPid) {
  std::string error;
  auto first = base::FileLock::TryAcquire(dir_ / "lock", &error);
  ASSERT_NE(first, nullptr) << error;
  auto second = base::FileLock::TryAcquire(dir_ / "lock", &error);
  EXPECT_EQ(second, nullptr);
  EXPECT_THAT(error, HasSubstr("held by another process (pid " + std::to_string(getpid()) + ")"));
  first.reset();
  second = base::FileLock::TryAcquire(dir_ / "lock", &error);
  EXPECT_NE(second, nullptr) << error;
}

TEST_F(FileLockTest, ReleasedWhenTheHolderIsKilled) {
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::string error;
    auto lock = base::FileLock::TryAcquire(dir_ / "lock", &error);
    const char ok = lock != nullptr ? '1' : '0';
    if (write(ready[1], &ok, 1) != 1) _exit(2);
    pause();  // until killed, holding the lock
    _exit(0);
  }
  char ok = 0;
  ASSERT_EQ(read(ready[0], &ok, 1), 1);
  ASSERT_EQ(ok, '1');
  std::string error;
  EXPECT_EQ(base::FileLock::TryAcquire(dir_ / "lock", &error), nullptr);
  EXPECT_THAT(error, HasSubstr("(pid " + std::to_string(child) + ")"));
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  EXPECT_NE(base::FileLock::TryAcquire(dir_ / "lock", &error), nullptr) << error;
  close(ready[0]);
  close(ready[1]);
}

TEST_F(FileLockTest, AFolderThatCannotHoldTheFileIsReported) {
  std::string error;
  EXPECT_EQ(base::FileLock::TryAcquire(dir_ / "missing" / "lock", &error), nullptr);
  EXPECT_THAT(error, HasSubstr("cannot open the lock file"));
}

}  // namespace
}  // namespace wheelwear::server
