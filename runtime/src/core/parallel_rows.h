// Deterministic row-parallel loops for core: work is split into fixed blocks whose boundaries do
// not depend on the thread count, so per-block results can be reduced in block order. The blocks
// run on the shared job system (core/job_system.h), never on threads started here.
#pragma once

#include <penumbra/core/job_system.h>

#include <algorithm>
#include <cstddef>

namespace penumbra::core::detail {

// Parts to cut `blocks` into: `requested` (0 = the job system's concurrency), at most `blocks`.
inline int resolveThreads(int requested, std::size_t blocks, JobSystem* jobs = nullptr) {
  int t = requested > 0 ? requested : (jobs ? *jobs : defaultJobSystem()).concurrency();
  t = std::max(t, 1);
  return static_cast<int>(
      std::min<std::size_t>(static_cast<std::size_t>(t), std::max<std::size_t>(blocks, 1)));
}

// Calls fn(block) for block = 0..blocks-1; part k of `threads` parts takes blocks k, k + parts,
// ... fn must only write state owned by its block.
template <typename Fn>
void forEachBlock(std::size_t blocks, int threads, Fn&& fn, JobSystem* jobs = nullptr) {
  const int parts = resolveThreads(threads, blocks, jobs);
  if (parts <= 1) {
    for (std::size_t b = 0; b < blocks; ++b) fn(b);
    return;
  }
  parallelFor(jobs, parts, [&](int k) {
    for (std::size_t b = static_cast<std::size_t>(k); b < blocks;
         b += static_cast<std::size_t>(parts))
      fn(b);
  });
}

}  // namespace penumbra::core::detail
