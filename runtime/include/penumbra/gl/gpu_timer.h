// GPU time of a span of GL commands, read back without stalling the pipeline: GL_TIME_ELAPSED
// queries (core since OpenGL 3.3) in a ring of three, each read when the span is timed again
// three frames later. A result not ready by then is skipped rather than waited for, so lastMs()
// may lag by a few frames; it is what the GPU spent, not the CPU's submission time.
//
// Time-elapsed queries do not nest: one GpuTimer's begin()/end() must not enclose another's.
// Needs a current OpenGL 3.3+ context on the thread that calls begin/end; queries are created on
// first use and deleted with the object (same context).
#pragma once

namespace penumbra::gl {

class GpuTimer {
 public:
  GpuTimer() = default;
  GpuTimer(GpuTimer&& other) noexcept;
  GpuTimer& operator=(GpuTimer&& other) noexcept;
  GpuTimer(const GpuTimer&) = delete;
  GpuTimer& operator=(const GpuTimer&) = delete;
  ~GpuTimer();

  void begin();
  void end();
  // Milliseconds of the latest span whose result came back, or −1 before any did.
  double lastMs() const { return lastMs_; }

 private:
  static constexpr int kRing = 3;
  unsigned queries_[kRing] = {};
  bool issued_[kRing] = {};
  int next_ = 0;
  bool open_ = false;
  double lastMs_ = -1.0;
};

}  // namespace penumbra::gl
