// Reading input files that the bake did not make, as hostile bytes: the path is checked before
// anything opens it, only regular files are read, a read never takes more than the size the file
// had when it was opened, and a program may confine every read to one directory tree.
//
// Why: a device (/dev/zero, /dev/urandom), a FIFO or a directory given as a map, mesh, scene file,
// cube face or glTF buffer used to be read until memory ran out or to block forever. Here `stat`
// runs before `open`, `open` uses O_NONBLOCK (a FIFO swapped in between cannot block it) and
// `fstat` on the descriptor re-checks that the same regular file was opened.
//
// Confinement: glTF allows relative URIs above the asset's directory ("../textures/x.png"), and
// scene files may name meshes and maps anywhere, so by default any path the process can read is
// read. A pipeline that bakes untrusted content calls setInputRoot(dir) once, before any reading
// starts (penumbra-bake --confine DIR): then every read through this header must resolve —
// symbolic links and ".." followed — to a path inside that directory tree, or fails with
// Status::invalid naming the path and the root. The root is process-wide on purpose: it must
// hold for every reader a bake calls, including the ones a scene bake reaches on its own.
#pragma once

#include <penumbra/core/status.h>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace penumbra::bake {

// Confines every later read to the tree under `dir` (which must be an existing directory; usage
// error otherwise). An empty `dir` lifts the confinement. Not thread-safe: call it before any
// reading starts.
core::Status setInputRoot(const std::string& dir);
// The resolved root, or "" when reads are not confined.
const std::string& inputRoot();

// Status::invalid when reads are confined and `path` (resolved) lies outside the root; the path
// need not exist (its existing prefix is resolved). Ok when not confined.
core::Status checkConfined(const std::string& path);

// What a reader can rely on before it opens `path` itself (OpenEXR, a pack mapper): the path is
// confined (above), exists (Status::io "no such file") and is a regular file after following
// symbolic links (Status::io naming what it is instead: a directory, a character device, ...).
// `sizeOut`, if given, receives its size in bytes.
core::Status checkInputFile(const std::string& path, std::uint64_t* sizeOut = nullptr);

// Reads the whole regular file at `path` after checkInputFile: opened O_RDONLY | O_NONBLOCK, the
// descriptor re-checked with fstat (same file, still regular), at most the size it had then, and
// at most `maxBytes` (Status::invalid when it is larger). A file that shrinks while being read is
// Status::io.
core::Status readInputFile(const std::string& path, std::string* out,
                           std::uint64_t maxBytes = std::numeric_limits<std::uint64_t>::max());
core::Status readInputFile(const std::string& path, std::vector<unsigned char>* out,
                           std::uint64_t maxBytes = std::numeric_limits<std::uint64_t>::max());

}  // namespace penumbra::bake
