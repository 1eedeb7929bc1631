// Atomic output files: the target path holds either its old content or the complete new content,
// never a prefix, even if the process dies or the disk fills up midway.
//
// How: the bytes go to a temporary file in the target's own directory (".<name>.tmp.<pid>.<n>",
// created exclusively, so concurrent writers never share one), which is fsync'ed, renamed over the
// target (atomic on POSIX within one file system) and then the directory is fsync'ed so the rename
// itself survives a power cut. On any failure the temporary file is removed, the old target is left
// untouched, and a Status::io naming the path and the reason is returned. If the target already
// exists, the new file takes over its permission bits. A symbolic link at the target is followed:
// the file it names is replaced and the link stays.
//
// Targets that are not regular files are never renamed over (that would replace a device node,
// or the /dev/stdout link, with a file): a character or block device, a FIFO or socket, and any
// path whose links lead into /proc (/dev/stdout, /dev/fd/N) is opened and written in place
// (O_TRUNC, no temporary; not atomic, and a full device is a Status::io as for a full disk). A
// directory is a Status::io.
#pragma once

#include <penumbra/core/status.h>

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

namespace penumbra::bake {

// Writes `bytes` to `path` atomically (see above).
core::Status writeFileAtomic(const std::string& path, std::string_view bytes);

// Where a streaming producer writes its bytes. Each write appends; an error from write() is
// sticky (later writes fail too) and is what writeFileAtomic returns.
class AtomicFileSink {
 public:
  virtual ~AtomicFileSink() = default;
  virtual core::Status write(const void* data, std::size_t size) = 0;
  core::Status write(std::string_view bytes) { return write(bytes.data(), bytes.size()); }
  // Bytes written so far.
  virtual std::size_t size() const = 0;
};

// Streaming variant for outputs too large to assemble in memory: `produce` writes the content
// through the sink. If `produce` returns an error (or throws), the write is abandoned: the
// temporary file is removed, the old target stays, and that error (an exception becomes
// Status::internal) is returned unchanged.
core::Status writeFileAtomic(const std::string& path,
                             const std::function<core::Status(AtomicFileSink&)>& produce);

}  // namespace penumbra::bake
