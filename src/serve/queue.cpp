#include "serve/queue.h"

namespace warpreel::serve {
namespace {

thread_local bool t_shedding = false;

}  // namespace

bool ShedThisRequest() {
  return t_shedding;
}

SheddingQueue::SheddingQueue(int workers, std::size_t backlog)
    : workers_(static_cast<std::size_t>(workers)), backlog_(backlog) {
  for (int i = 0; i < workers; ++i) threads_.emplace_back([this] { Work(false); });
  threads_.emplace_back([this] { Work(true); });
}

SheddingQueue::~SheddingQueue() {
  shutdown();
}

void SheddingQueue::enqueue(std::function<void()> fn) {
  {
    std::lock_guard lock(mutex_);
    // The job still has to run: it reads the request and closes the socket
    if (running_ + jobs_.size() < workers_ + backlog_)
      jobs_.push_back(std::move(fn));
    else
      shed_.push_back(std::move(fn));
  }
  ready_.notify_one();
  shed_ready_.notify_one();
}

void SheddingQueue::shutdown() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
  }
  ready_.notify_all();
  shed_ready_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void SheddingQueue::Work(bool shedding) {
  t_shedding = shedding;
  std::deque<std::function<void()>>& queue = shedding ? shed_ : jobs_;
  std::condition_variable& ready = shedding ? shed_ready_ : ready_;
  for (;;) {
    std::function<void()> job;
    {
      std::unique_lock lock(mutex_);
      ready.wait(lock, [&] { return !queue.empty() || stopping_; });
      // Connections accepted before the stop are still answered
      if (queue.empty()) return;
      job = std::move(queue.front());
      queue.pop_front();
      if (!shedding) ++running_;
    }
    job();
    if (!shedding) {
      std::lock_guard lock(mutex_);
      --running_;
    }
  }
}

}  // namespace warpreel::serve
