// Whether a directory can be seen by every node of a cluster: its file system's type (statfs),
// known network and cluster file systems against known local ones.
#pragma once

#include <string>

namespace penumbra::cli {

enum class FsReach { kShared, kLocal, kUnknown };

struct FsKind {
  FsReach reach = FsReach::kUnknown;
  std::string name;  // "nfs", "lustre", "ext4", "tmpfs", ... or "type 0x…"
};

// The file system holding `path` (which must exist); kUnknown with the numeric type when the
// type is neither on the shared nor on the local list (FUSE counts as unknown: sshfs is shared,
// many others are not).
FsKind fileSystemOf(const std::string& path);

}  // namespace penumbra::cli
