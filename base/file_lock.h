// An exclusive advisory lock on a file (flock(2)), held for the life of the object. The kernel
// releases it when the process ends, however it ends, so a crashed holder never leaves a stale
// lock behind (unlike a pid file checked by name).
#pragma once

#include <filesystem>
#include <memory>
#include <string>

namespace wheelwear::base {

class FileLock {
 public:
  // Creates `path` if needed and takes the lock without waiting. When another process holds it,
  // returns null with one line in `error` naming the file and, when it wrote its pid there, the
  // holder. The holder's pid is written to the file while the lock is held.
  static std::unique_ptr<FileLock> TryAcquire(const std::filesystem::path& path,
                                              std::string* error);
  ~FileLock();
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  explicit FileLock(int fd) : fd_(fd) {}
  int fd_;
};

}  // namespace wheelwear::base
