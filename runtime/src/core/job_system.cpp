// The default JobSystem: one shared pool, created once, whose workers sleep on a condition variable
// between loops; tasks are handed out by an atomic counter so fast workers take more.
#include <penumbra/core/job_system.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace penumbra::core {
namespace {

thread_local bool tInsideLoop = false;  // a task of some loop runs on this thread

void runSerial(int count, void (*task)(void*, int), void* context) {
  for (int i = 0; i < count; ++i) task(context, i);
}

class SerialJobSystem final : public JobSystem {
 public:
  int concurrency() const override { return 1; }
  void parallelFor(int count, void (*task)(void*, int), void* context) override {
    runSerial(count, task, context);
  }
};

class PoolJobSystem final : public JobSystem {
 public:
  PoolJobSystem() {
    const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
    for (unsigned t = 1; t < hw; ++t) workers_.emplace_back([this] { workerLoop(); });
  }
  ~PoolJobSystem() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& w : workers_) w.join();
  }

  int concurrency() const override { return int(workers_.size()) + 1; }

  void parallelFor(int count, void (*task)(void*, int), void* context) override {
    // One loop at a time uses the workers; a nested loop, or one started while another runs,
    // goes on its caller's thread (never waits for the pool: no deadlock, no priority inversion).
    if (workers_.empty() || tInsideLoop || !loop_.try_lock()) {
      runSerial(count, task, context);
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      task_ = task;
      context_ = context;
      count_ = count;
      next_.store(0, std::memory_order_relaxed);
      busy_ = int(workers_.size());
      ++generation_;
    }
    wake_.notify_all();
    work();
    {
      std::unique_lock<std::mutex> lock(mutex_);
      done_.wait(lock, [this] { return busy_ == 0; });
      task_ = nullptr;
    }
    loop_.unlock();
  }

 private:
  void work() {
    tInsideLoop = true;
    for (int i = next_.fetch_add(1, std::memory_order_relaxed); i < count_;
         i = next_.fetch_add(1, std::memory_order_relaxed))
      task_(context_, i);
    tInsideLoop = false;
  }

  void workerLoop() {
    unsigned long long seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
        if (stop_) return;
        seen = generation_;
      }
      work();
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (--busy_ == 0) done_.notify_one();
      }
    }
  }

  std::mutex loop_;  // held by the thread whose loop owns the workers
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  void (*task_)(void*, int) = nullptr;
  void* context_ = nullptr;
  int count_ = 0;
  std::atomic<int> next_{0};
  int busy_ = 0;
  unsigned long long generation_ = 0;
  bool stop_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace

JobSystem& defaultJobSystem() {
  static PoolJobSystem pool;
  return pool;
}

JobSystem& serialJobSystem() {
  static SerialJobSystem serial;
  return serial;
}

}  // namespace penumbra::core
