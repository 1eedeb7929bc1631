// Deterministic row-parallel loops for core: work is split into fixed blocks whose boundaries do
// not depend on the thread count, so per-block results can be reduced in block order.
#pragma once

#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace penumbra::core::detail {

// 0 means "all hardware threads".
inline int resolveThreads(int requested, std::size_t blocks) {
  int t = requested > 0 ? requested : static_cast<int>(std::thread::hardware_concurrency());
  t = std::max(t, 1);
  return static_cast<int>(
      std::min<std::size_t>(static_cast<std::size_t>(t), std::max<std::size_t>(blocks, 1)));
}

// Calls fn(block) for block = 0..blocks-1; block b runs on thread b % threads. fn must only write
// state owned by its block.
template <typename Fn>
void forEachBlock(std::size_t blocks, int threads, Fn&& fn) {
  const int t = resolveThreads(threads, blocks);
  if (t <= 1) {
    for (std::size_t b = 0; b < blocks; ++b) fn(b);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(t));
  for (int k = 0; k < t; ++k) {
    pool.emplace_back([&, k] {
      for (std::size_t b = static_cast<std::size_t>(k); b < blocks;
           b += static_cast<std::size_t>(t))
        fn(b);
    });
  }
  for (auto& th : pool) th.join();
}

}  // namespace penumbra::core::detail
