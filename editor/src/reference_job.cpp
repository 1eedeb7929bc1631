// Background progressive reference (reference_job.h).
#include "reference_job.h"

#include <chrono>

namespace penumbra::editor {

int referenceCubeSize(std::size_t vertices) {
  int m = 32;
  while (m > 8 && double(vertices) * 3.0 * double(m) * double(m) > 3e8) m /= 2;
  return m;
}

ReferenceJob::ReferenceJob(std::vector<bake::WorldMesh> meshes) : meshes_(std::move(meshes)) {
  thread_ = std::thread([this] { run(); });
}

ReferenceJob::~ReferenceJob() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
  }
  cancel_ = true;
  changed_.notify_all();
  thread_.join();
}

void ReferenceJob::postLighting(std::uint64_t key, core::EnvironmentMap cube) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (key == postedKey_) return;
  postedKey_ = key;
  posted_.emplace(key, std::move(cube));
  cancel_ = true;  // the pass in flight is for the old lighting
  changed_.notify_all();
}

bool ReferenceJob::latest(std::uint64_t version, ReferenceSnapshot* out) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (snapshot_.version <= version) return false;
  *out = snapshot_;
  return true;
}

core::Status ReferenceJob::waitUntilDone() const {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] {
    return !error_.empty() || (snapshot_.lightingKey == postedKey_ && snapshot_.done());
  });
  return error_.empty() ? core::Status::ok() : core::Status::internal(error_);
}

std::string ReferenceJob::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

void ReferenceJob::run() {
  std::optional<bake::ReferenceRadiance> ref;
  std::uint64_t key = 0, version = 0;
  auto start = std::chrono::steady_clock::now();
  int cubeSize = 0;
  for (;;) {
    std::optional<std::pair<std::uint64_t, core::EnvironmentMap>> next;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [&] { return quit_ || posted_ || (ref && !ref->done()); });
      if (quit_) return;
      if (posted_) {
        next = std::move(posted_);
        posted_.reset();
        cancel_ = false;
      }
    }
    if (next) {
      core::Status st = core::Status::ok();
      if (!ref) {
        auto made = bake::ReferenceRadiance::create(meshes_, next->second);
        if (made) ref.emplace(std::move(*made));
        st = made.status();
      } else {
        st = ref->restart(next->second);
      }
      if (!st) {
        std::lock_guard<std::mutex> lock(mutex_);
        error_ = st.message();
        changed_.notify_all();
        return;
      }
      key = next->first;
      cubeSize = next->second.cubeSize();
      start = std::chrono::steady_clock::now();
    }
    // About two million candidate rays a pass: a snapshot every second or so.
    const std::size_t texels = std::max<std::size_t>(
        16, std::size_t(4e6 / double(std::max<std::size_t>(ref->vertexCount(), 1))));
    ref->runPass(texels, nullptr, &cancel_);
    if (cancel_) continue;  // a new lighting was posted mid-pass
    ReferenceSnapshot s;
    s.lightingKey = key;
    s.version = ++version;
    s.texelsDone = ref->texelsDone();
    s.texelCount = ref->texelCount();
    s.cubeSize = cubeSize;
    s.rays = ref->raysTraced();
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (std::size_t i = 0; i < meshes_.size(); ++i) s.irradianceOverPi.push_back(ref->estimate(i));
    std::lock_guard<std::mutex> lock(mutex_);
    snapshot_ = std::move(s);
    changed_.notify_all();
  }
}

}  // namespace penumbra::editor
