// Ring of GL_TIME_ELAPSED queries read without waiting (gpu_timer.h).
#include <penumbra/gl/gpu_timer.h>

#include <epoxy/gl.h>

#include <utility>

namespace penumbra::gl {

GpuTimer::GpuTimer(GpuTimer&& o) noexcept { *this = std::move(o); }

GpuTimer& GpuTimer::operator=(GpuTimer&& o) noexcept {
  if (this == &o) return *this;
  if (queries_[0]) glDeleteQueries(kRing, queries_);
  for (int i = 0; i < kRing; ++i) {
    queries_[i] = std::exchange(o.queries_[i], 0u);
    issued_[i] = std::exchange(o.issued_[i], false);
  }
  next_ = o.next_;
  open_ = std::exchange(o.open_, false);
  lastMs_ = o.lastMs_;
  return *this;
}

GpuTimer::~GpuTimer() {
  if (queries_[0]) glDeleteQueries(kRing, queries_);
}

void GpuTimer::begin() {
  if (!queries_[0]) glGenQueries(kRing, queries_);
  const int slot = next_;
  if (issued_[slot]) {
    GLint ready = 0;
    glGetQueryObjectiv(queries_[slot], GL_QUERY_RESULT_AVAILABLE, &ready);
    if (ready) {
      GLuint64 ns = 0;
      glGetQueryObjectui64v(queries_[slot], GL_QUERY_RESULT, &ns);
      lastMs_ = double(ns) * 1e-6;
    }
    issued_[slot] = false;
  }
  glBeginQuery(GL_TIME_ELAPSED, queries_[slot]);
  open_ = true;
}

void GpuTimer::end() {
  if (!open_) return;
  glEndQuery(GL_TIME_ELAPSED);
  issued_[next_] = true;
  next_ = (next_ + 1) % kRing;
  open_ = false;
}

}  // namespace penumbra::gl
