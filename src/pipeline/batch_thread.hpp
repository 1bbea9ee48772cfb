#pragma once
// Work handed to a second thread in batches through a bounded queue: the outage study's branches
// (outage_branches.hpp) and the results' formatting and writing (sink_thread.hpp) run beside the
// main run instead of after or inside it. The items are processed in the order pushed, one at a
// time, so the results do not depend on the thread. Memory: at most max_batches + 2 batches.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace dkf::pipeline {

template <class T>
class BatchThread {
 public:
  /// work is called on the thread with every item, in order. What it throws stops the thread and
  /// is rethrown by the next push() that must wait, or by finish().
  BatchThread(std::function<void(T&)> work, std::size_t batch, std::size_t max_batches)
      : work_(std::move(work)),
        batch_size_(batch),
        max_batches_(max_batches),
        thread_([this] { loop(); }) {
    batch_.reserve(batch_size_);
  }
  BatchThread(const BatchThread&) = delete;
  BatchThread& operator=(const BatchThread&) = delete;
  /// Without finish() (the main run threw): stops the thread, dropping what it had not done.
  ~BatchThread() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard<std::mutex> l(m_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }

  void push(T&& item) {
    batch_.push_back(std::move(item));
    if (batch_.size() >= batch_size_) flush();
  }
  /// Waits for the last item; rethrows what the work threw.
  void finish() {
    flush();
    {
      std::lock_guard<std::mutex> l(m_);
      done_ = true;
    }
    cv_.notify_all();
    thread_.join();
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void flush() {
    if (batch_.empty()) return;
    std::unique_lock<std::mutex> l(m_);
    cv_.wait(l, [&] { return queue_.size() < max_batches_ || failed_; });
    if (failed_) {
      l.unlock();
      thread_.join();
      std::rethrow_exception(error_);
    }
    queue_.push_back(std::move(batch_));
    // A batch the thread is done with, emptied but with its memory: no allocation per batch (and
    // none freed on the other thread).
    if (!spare_.empty()) {
      batch_ = std::move(spare_.back());
      spare_.pop_back();
    } else {
      batch_ = std::vector<T>();
    }
    l.unlock();
    cv_.notify_all();
    batch_.reserve(batch_size_);
  }

  void loop() {
    try {
      for (;;) {
        std::vector<T> b;
        {
          std::unique_lock<std::mutex> l(m_);
          cv_.wait(l, [&] { return !queue_.empty() || done_ || stop_; });
          if (stop_ || queue_.empty()) return;
          b = std::move(queue_.front());
          queue_.pop_front();
        }
        cv_.notify_all();
        for (T& item : b) work_(item);
        b.clear();
        std::lock_guard<std::mutex> l(m_);
        spare_.push_back(std::move(b));
      }
    } catch (...) {
      {
        std::lock_guard<std::mutex> l(m_);
        error_ = std::current_exception();
        failed_ = true;
      }
      cv_.notify_all();
    }
  }

  std::function<void(T&)> work_;
  std::size_t batch_size_, max_batches_;
  std::vector<T> batch_;
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<std::vector<T>> queue_;
  std::vector<std::vector<T>> spare_;  // at most max_batches + 1
  bool done_ = false, stop_ = false, failed_ = false;
  std::exception_ptr error_;
  std::thread thread_;  // last: started after everything it uses
};

}  // namespace dkf::pipeline
