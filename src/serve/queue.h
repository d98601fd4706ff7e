#pragma once
// How `warpreel serve` stays responsive under a burst: work beyond a small capacity is refused
// at once with 503, never queued, so no request waits behind others that are already stale.
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <semaphore>
#include <thread>
#include <vector>

#include <httplib.h>

namespace warpreel::serve {

/// cpp-httplib's task queue with a bound. Its own ThreadPool queues every accepted connection
/// without limit; this one hands connections beyond the workers and a backlog to one more
/// thread, which answers each at once (ShedThisRequest() is true there).
class SheddingQueue final : public httplib::TaskQueue {
 public:
  /// `workers` threads serve connections; up to `backlog` more wait; the rest are shed.
  SheddingQueue(int workers, std::size_t backlog);
  ~SheddingQueue() override;
  void enqueue(std::function<void()> fn) override;
  void shutdown() override;

 private:
  void Work(bool shedding);

  std::mutex mutex_;
  std::condition_variable ready_, shed_ready_;
  std::deque<std::function<void()>> jobs_, shed_;
  std::size_t workers_, backlog_;
  std::size_t running_ = 0;  ///< jobs the workers are on
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

/// True while the current thread serves a connection the queue had no room for.
bool ShedThisRequest();

/// One of a few slots (pictures drawn at once, tests run at once), taken without waiting.
class Slot {
 public:
  explicit Slot(std::counting_semaphore<>& s) : s_(s), held_(s.try_acquire()) {}
  ~Slot() {
    if (held_) s_.release();
  }
  explicit operator bool() const { return held_; }

 private:
  std::counting_semaphore<>& s_;
  bool held_;
};

}  // namespace warpreel::serve
