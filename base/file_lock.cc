#include "base/file_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace wheelwear::base {
namespace {

// The pid the holder wrote, "" when there is none to read.
std::string ReadHolder(int fd) {
  char buf[32] = {};
  const ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
  std::string pid = n > 0 ? std::string(buf, static_cast<size_t>(n)) : std::string();
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
  return pid;
}

}  // namespace

std::unique_ptr<FileLock> FileLock::TryAcquire(const std::filesystem::path& path,
                                               std::string* error) {
  const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    *error = path.string() + ": cannot open the lock file: " + std::strerror(errno);
    return nullptr;
  }
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    if (err == EWOULDBLOCK) {
      const std::string holder = ReadHolder(fd);
      *error = path.string() + ": held by another process" +
               (holder.empty() ? std::string() : " (pid " + holder + ")");
    } else {
      *error = path.string() + ": cannot lock: " + std::strerror(err);
    }
    close(fd);
    return nullptr;
  }
  const std::string pid = std::to_string(getpid()) + "\n";
  // A failed write leaves the lock held without the pid: only a refused start's message loses it.
  [[maybe_unused]] const bool written =
      ftruncate(fd, 0) == 0 && pwrite(fd, pid.data(), pid.size(), 0) > 0;
  return std::unique_ptr<FileLock>(new FileLock(fd));
}

FileLock::~FileLock() {
  // Emptied first, so that a pid read later never names a process that no longer holds it.
  [[maybe_unused]] const int emptied = ftruncate(fd_, 0);
  close(fd_);  // releases the lock
}

}  // namespace wheelwear::base
