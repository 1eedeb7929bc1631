// File system types (slurm_shared_fs.h): the magic numbers of linux/magic.h and of the cluster
// file systems' own headers (Lustre, GPFS, BeeGFS, PanFS, WekaFS).
#include "slurm_shared_fs.h"

#include <sys/vfs.h>

#include <cstdio>

namespace penumbra::cli {
namespace {

struct Known {
  unsigned long magic;
  const char* name;
  FsReach reach;
};

constexpr Known kKnown[] = {
    {0x6969, "nfs", FsReach::kShared},        {0xFF534D42, "cifs", FsReach::kShared},
    {0xFE534D42, "smb2", FsReach::kShared},   {0x517B, "smb", FsReach::kShared},
    {0x0BD00BD0, "lustre", FsReach::kShared}, {0x47504653, "gpfs", FsReach::kShared},
    {0x00C36400, "ceph", FsReach::kShared},   {0x19830326, "beegfs", FsReach::kShared},
    {0xAAD7AAEA, "panfs", FsReach::kShared},  {0x5346414F, "afs", FsReach::kShared},
    {0x01161970, "gfs2", FsReach::kShared},   {0x7461636F, "ocfs2", FsReach::kShared},
    {0x01021997, "9p", FsReach::kShared},     {0x65735546, "fuse", FsReach::kUnknown},
    {0xEF53, "ext4", FsReach::kLocal},        {0x58465342, "xfs", FsReach::kLocal},
    {0x9123683E, "btrfs", FsReach::kLocal},   {0x2FC12FC1, "zfs", FsReach::kLocal},
    {0x01021994, "tmpfs", FsReach::kLocal},   {0x794C7630, "overlayfs", FsReach::kLocal},
    {0xF2F52010, "f2fs", FsReach::kLocal},    {0x4D44, "vfat", FsReach::kLocal},
    {0x5346544E, "ntfs", FsReach::kLocal},
};

}  // namespace

FsKind fileSystemOf(const std::string& path) {
  struct statfs st {};
  FsKind k;
  if (statfs(path.c_str(), &st) != 0) {
    k.name = "unknown (statfs failed)";
    return k;
  }
  const unsigned long type = static_cast<unsigned long>(st.f_type) & 0xFFFFFFFFul;
  for (const Known& e : kKnown)
    if (e.magic == type) {
      k.reach = e.reach;
      k.name = e.name;
      return k;
    }
  char buf[32];
  std::snprintf(buf, sizeof buf, "type 0x%lx", type);
  k.name = buf;
  return k;
}

}  // namespace penumbra::cli
