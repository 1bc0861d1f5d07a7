// Clang's thread-safety analysis (-Wthread-safety): which mutex guards which member, and which
// functions need it held, checked at compile time in the Clang build; the macros expand to
// nothing elsewhere. They are prefixed TSA_, as Abseil (which gRPC includes) defines the plain
// names. `Mutex` and `MutexLock` are a std::mutex and a scoped lock the analysis understands
// (libstdc++'s own are not annotated); `CondVar` waits on a MutexLock.
// (The attributes: https://clang.llvm.org/docs/ThreadSafetyAnalysis.html.)
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>

#if defined(__clang__)
#define WHEELWEAR_THREAD_ATTRIBUTE(x) __attribute__((x))
#else
#define WHEELWEAR_THREAD_ATTRIBUTE(x)
#endif

#define TSA_CAPABILITY(x) WHEELWEAR_THREAD_ATTRIBUTE(capability(x))
#define TSA_SCOPED_CAPABILITY WHEELWEAR_THREAD_ATTRIBUTE(scoped_lockable)
#define TSA_GUARDED_BY(x) WHEELWEAR_THREAD_ATTRIBUTE(guarded_by(x))
#define TSA_PT_GUARDED_BY(x) WHEELWEAR_THREAD_ATTRIBUTE(pt_guarded_by(x))
#define TSA_REQUIRES(...) WHEELWEAR_THREAD_ATTRIBUTE(requires_capability(__VA_ARGS__))
#define TSA_EXCLUDES(...) WHEELWEAR_THREAD_ATTRIBUTE(locks_excluded(__VA_ARGS__))
#define TSA_ACQUIRE(...) WHEELWEAR_THREAD_ATTRIBUTE(acquire_capability(__VA_ARGS__))
#define TSA_RELEASE(...) WHEELWEAR_THREAD_ATTRIBUTE(release_capability(__VA_ARGS__))
#define TSA_NO_THREAD_SAFETY_ANALYSIS WHEELWEAR_THREAD_ATTRIBUTE(no_thread_safety_analysis)

namespace wheelwear::base {

class TSA_CAPABILITY("mutex") Mutex {
 public:
  void lock() TSA_ACQUIRE() { mu_.lock(); }
  void unlock() TSA_RELEASE() { mu_.unlock(); }

 private:
  std::mutex mu_;
};

// Holds a Mutex for its scope. Unlock and Lock let a caller leave the lock for a while (and
// let a CondVar wait on it).
class TSA_SCOPED_CAPABILITY MutexLock {
 public:
  explicit MutexLock(Mutex* mu) TSA_ACQUIRE(mu) : mu_(mu) { mu_->lock(); }
  ~MutexLock() TSA_RELEASE() {
    if (held_) mu_->unlock();
  }
  MutexLock(const MutexLock&) = delete;
  MutexLock& operator=(const MutexLock&) = delete;
  void Unlock() TSA_RELEASE() {
    mu_->unlock();
    held_ = false;
  }
  void Lock() TSA_ACQUIRE() {
    mu_->lock();
    held_ = true;
  }
  // BasicLockable, for CondVar: the analysis sees the lock held across a wait.
  void lock() TSA_NO_THREAD_SAFETY_ANALYSIS { mu_->lock(); }
  void unlock() TSA_NO_THREAD_SAFETY_ANALYSIS { mu_->unlock(); }

 private:
  Mutex* mu_;
  bool held_ = true;
};

class CondVar {
 public:
  // Waits until notified or `deadline`; false on timeout. The lock is held again on return.
  bool WaitUntil(MutexLock* lock, std::chrono::steady_clock::time_point deadline) {
    return cv_.wait_until(*lock, deadline) == std::cv_status::no_timeout;
  }
  void Wait(MutexLock* lock) { cv_.wait(*lock); }
  void NotifyAll() { cv_.notify_all(); }
  void NotifyOne() { cv_.notify_one(); }

 private:
  std::condition_variable_any cv_;
};

}  // namespace wheelwear::base
