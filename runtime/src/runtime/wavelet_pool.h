// A fixed std::thread pool for the wavelet product: run(fn) calls fn(t) for t = 0..size−1, part 0
// on the caller, and returns when all are done. Workers sleep on a condition variable between
// frames.
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace penumbra::runtime::detail {

class WaveletPool {
 public:
  explicit WaveletPool(int threads);
  ~WaveletPool();
  int size() const { return int(workers_.size()) + 1; }
  void run(const std::function<void(int)>& fn);

 private:
  void loop(int part);
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(int)>* job_ = nullptr;
  unsigned long long generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace penumbra::runtime::detail
