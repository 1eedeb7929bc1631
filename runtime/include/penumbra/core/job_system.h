// How Penumbra runs work in parallel: always through a JobSystem, never by starting threads of its
// own per call or per object. A game hands in its own job system (implement parallelFor on its
// scheduler); otherwise defaultJobSystem() is used: ONE process-wide pool of
// hardware_concurrency() − 1 worker threads (the caller is the last worker), created on first use
// and joined at exit. No other Penumbra code creates a thread.
//
// Determinism: every Penumbra caller cuts its work into parts whose boundaries and reduction order
// do not depend on how many run at once, so results are byte-identical on any job system.
#pragma once

#include <utility>

namespace penumbra::core {

class JobSystem {
 public:
  virtual ~JobSystem() = default;
  // Tasks that can usefully run at once (>= 1); callers cut their work into about this many parts.
  virtual int concurrency() const = 0;
  // Calls task(context, i) for every i in [0, count), in any order, on any threads, and returns
  // when every call has returned. May be called from several threads at once, and from inside a
  // task (the default pool then runs the inner loop on the calling thread).
  virtual void parallelFor(int count, void (*task)(void* context, int index), void* context) = 0;
};

// The shared pool described above.
JobSystem& defaultJobSystem();
// Runs every task on the calling thread, in index order (concurrency 1).
JobSystem& serialJobSystem();

// fn(i) for i in [0, count) on `jobs` (null: the default pool), without allocating.
template <typename Fn>
void parallelFor(JobSystem* jobs, int count, Fn&& fn) {
  if (count <= 0) return;
  JobSystem& j = jobs ? *jobs : defaultJobSystem();
  if (count == 1 || j.concurrency() == 1) {
    for (int i = 0; i < count; ++i) fn(i);
    return;
  }
  j.parallelFor(
      count, [](void* c, int i) { (*static_cast<std::remove_reference_t<Fn>*>(c))(i); },
      const_cast<void*>(static_cast<const void*>(&fn)));
}

}  // namespace penumbra::core
